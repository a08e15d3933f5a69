// Convex support polygons in the horizontal plane, as half-planes n'p <= offset (world
// frame, [m]): a rotated foot rectangle, or the convex hull of two feet (double support).
#pragma once

#include <cmath>

namespace walkreach::wpg {

struct ConvexPolygon {
  static constexpr int kMaxEdges = 8;
  int count = 0;
  double nx[kMaxEdges] = {}, ny[kMaxEdges] = {};  // outward unit normals
  double offset[kMaxEdges] = {};                  // [m]
  double cx = 0.0, cy = 0.0;                      // [m] centroid of the vertices

  bool contains(double x, double y, double tolerance = 0.0) const {
    for (int e = 0; e < count; ++e) {
      if (nx[e] * x + ny[e] * y > offset[e] + tolerance) return false;
    }
    return count > 0;
  }
  // Signed distance to the boundary, positive inside.  [m]
  double margin(double x, double y) const {
    double m = 1e9;
    for (int e = 0; e < count; ++e) {
      const double d = offset[e] - (nx[e] * x + ny[e] * y);
      m = d < m ? d : m;
    }
    return m;
  }
  void shrink(double by) {
    for (int e = 0; e < count; ++e) offset[e] -= by;
  }
};

// Corners of a rectangle centred at (x, y), yaw [rad], half extents hx (along the foot),
// hy (across), counter-clockwise.
inline void rectangle_corners(double x, double y, double yaw, double hx, double hy, double cx[4], double cy[4]) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double lx[4] = {hx, -hx, -hx, hx};
  const double ly[4] = {hy, hy, -hy, -hy};
  for (int i = 0; i < 4; ++i) {
    cx[i] = x + c * lx[i] - s * ly[i];
    cy[i] = y + s * lx[i] + c * ly[i];
  }
}

inline ConvexPolygon rectangle_polygon(double x, double y, double yaw, double hx, double hy) {
  ConvexPolygon p;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double n[4][2] = {{c, s}, {-c, -s}, {-s, c}, {s, -c}};
  const double h[4] = {hx, hx, hy, hy};
  p.count = 4;
  for (int e = 0; e < 4; ++e) {
    p.nx[e] = n[e][0];
    p.ny[e] = n[e][1];
    p.offset[e] = n[e][0] * x + n[e][1] * y + h[e];
  }
  p.cx = x;
  p.cy = y;
  return p;
}

// Convex hull (Andrew's monotone chain) of up to 8 points, as half-planes. Collinear
// points are dropped.
inline ConvexPolygon hull_polygon(const double* px, const double* py, int n) {
  double x[8], y[8];
  int idx[8];
  for (int i = 0; i < n; ++i) idx[i] = i;
  // insertion sort by (x, y)
  for (int i = 1; i < n; ++i) {
    const int k = idx[i];
    int j = i - 1;
    while (j >= 0 && (px[idx[j]] > px[k] || (px[idx[j]] == px[k] && py[idx[j]] > py[k]))) {
      idx[j + 1] = idx[j];
      --j;
    }
    idx[j + 1] = k;
  }
  int h = 0;
  double hx[17], hy[17];
  auto cross = [&](int a, int b, double qx, double qy) {
    return (hx[b] - hx[a]) * (qy - hy[a]) - (hy[b] - hy[a]) * (qx - hx[a]);
  };
  for (int i = 0; i < n; ++i) {
    const double qx = px[idx[i]], qy = py[idx[i]];
    while (h >= 2 && cross(h - 2, h - 1, qx, qy) <= 1e-12) --h;
    hx[h] = qx;
    hy[h] = qy;
    ++h;
  }
  const int lower = h + 1;
  for (int i = n - 2; i >= 0; --i) {
    const double qx = px[idx[i]], qy = py[idx[i]];
    while (h >= lower && cross(h - 2, h - 1, qx, qy) <= 1e-12) --h;
    hx[h] = qx;
    hy[h] = qy;
    ++h;
  }
  --h;  // last point repeats the first
  for (int i = 0; i < h && i < 8; ++i) {
    x[i] = hx[i];
    y[i] = hy[i];
  }
  if (h > 8) h = 8;
  ConvexPolygon p;
  p.count = h;
  double sx = 0.0, sy = 0.0;
  for (int i = 0; i < h; ++i) {
    const int j = (i + 1) % h;
    const double ex = x[j] - x[i], ey = y[j] - y[i];
    const double len = std::sqrt(ex * ex + ey * ey);
    // counter-clockwise hull: outward normal is (ey, -ex)
    p.nx[i] = ey / len;
    p.ny[i] = -ex / len;
    p.offset[i] = p.nx[i] * x[i] + p.ny[i] * y[i];
    sx += x[i];
    sy += y[i];
  }
  p.cx = h ? sx / h : 0.0;
  p.cy = h ? sy / h : 0.0;
  return p;
}

inline ConvexPolygon two_feet_hull(double x0, double y0, double yaw0, double x1, double y1, double yaw1, double hx,
                                   double hy) {
  double px[8], py[8];
  rectangle_corners(x0, y0, yaw0, hx, hy, px, py);
  rectangle_corners(x1, y1, yaw1, hx, hy, px + 4, py + 4);
  return hull_polygon(px, py, 8);
}

}  // namespace walkreach::wpg
