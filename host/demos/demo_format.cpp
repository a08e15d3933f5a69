#include "host/demos/demo_format.hpp"

#include "firmware/model/hrp2_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>

namespace walkreach::demos {

const std::vector<std::string>& hrp2_joint_names() {
  static const std::vector<std::string> names(std::begin(model::kHrp2JointNames), std::end(model::kHrp2JointNames));
  return names;
}

const std::vector<int>& upper_body_joints() {
  static const std::vector<int> idx = [] {
    std::vector<int> v;
    for (int i = 12; i < 30; ++i) v.push_back(i);
    return v;
  }();
  return idx;
}

double Trial::meta_number(const std::string& key) const {
  auto it = meta.find(key);
  if (it == meta.end()) throw DemoError("trial metadata has no '" + key + "'");
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || !std::isfinite(v)) throw DemoError("metadata '" + key + "' is not a number");
  return v;
}

int Trial::column(const std::string& joint) const {
  auto it = std::find(joint_names.begin(), joint_names.end(), joint);
  return it == joint_names.end() ? -1 : static_cast<int>(it - joint_names.begin());
}

static const char* kFixedColumns[] = {"time_s", "segment", "action", "event", "pelvis_x_m", "pelvis_y_m",
                                      "pelvis_yaw_rad"};
static constexpr int kFixed = 7;

void write_trial_csv(const std::string& path, const Trial& t) {
  std::ofstream out(path);
  if (!out) throw DemoError(path + ": cannot create");
  out << "# walkreach-demo v1\n";
  for (const auto& [k, v] : t.meta) out << "# " << k << "=" << v << "\n";
  for (int c = 0; c < kFixed; ++c) out << (c ? "," : "") << kFixedColumns[c];
  for (const auto& n : t.joint_names) out << "," << n;
  out << "\n";
  char buf[64];
  for (std::size_t s = 0; s < t.time.size(); ++s) {
    std::snprintf(buf, sizeof buf, "%.4f", t.time[s]);
    out << buf << "," << t.segment[s] << "," << t.action[s] << "," << t.event[s];
    for (double v : {t.pelvis_x[s], t.pelvis_y[s], t.pelvis_yaw[s]}) {
      std::snprintf(buf, sizeof buf, ",%.6f", v);
      out << buf;
    }
    for (double v : t.joints[s]) {
      std::snprintf(buf, sizeof buf, ",%.6f", v);
      out << buf;
    }
    out << "\n";
  }
  if (!out) throw DemoError(path + ": write failed");
}

static std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      f.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  f.push_back(cur);
  return f;
}

Trial read_trial_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DemoError(path + ": cannot open");
  Trial t;
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) -> DemoError {
    return DemoError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  if (!std::getline(in, line)) throw DemoError(path + ":1: empty file");
  ++line_no;
  if (line.rfind("# walkreach-demo v1", 0) != 0) throw fail("expected '# walkreach-demo v1' as the first line");
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;
      std::string key = line.substr(1, eq - 1);
      key.erase(0, key.find_first_not_of(' '));
      t.meta[key] = line.substr(eq + 1);
      continue;
    }
    header = split(line);
    break;
  }
  if (header.empty()) throw fail("no column header line");
  for (int c = 0; c < kFixed; ++c)
    if (static_cast<int>(header.size()) <= c || header[c] != kFixedColumns[c])
      throw fail(std::string("missing column '") + kFixedColumns[c] + "' (column " + std::to_string(c + 1) + ")");
  const auto& known = hrp2_joint_names();
  for (std::size_t c = kFixed; c < header.size(); ++c) {
    if (std::find(known.begin(), known.end(), header[c]) == known.end())
      throw fail("column '" + header[c] + "' is not a joint of the HRP-2 model");
    if (std::find(t.joint_names.begin(), t.joint_names.end(), header[c]) != t.joint_names.end())
      throw fail("duplicate column '" + header[c] + "'");
    t.joint_names.push_back(header[c]);
  }
  for (int j : upper_body_joints())
    if (t.column(known[j]) < 0) throw fail("missing column '" + known[j] + "' (upper-body joints are required)");
  const std::size_t ncol = header.size();
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line);
    if (f.size() != ncol)
      throw fail("expected " + std::to_string(ncol) + " fields, found " + std::to_string(f.size()));
    auto number = [&](std::size_t c) {
      char* end = nullptr;
      const double v = std::strtod(f[c].c_str(), &end);
      if (f[c].empty() || *end != '\0') throw fail("column '" + header[c] + "': '" + f[c] + "' is not a number");
      if (!std::isfinite(v)) throw fail("column '" + header[c] + "': non-finite value '" + f[c] + "'");
      return v;
    };
    const double time = number(0);
    if (!t.time.empty() && !(time > t.time.back())) throw fail("time_s does not increase");
    auto small_integer = [&](std::size_t c) {  // checked before the cast: no UB on 1e12
      const double v = number(c);
      if (!(v >= 0.0 && v <= 1e6) || v != std::floor(v))
        throw fail("column '" + header[c] + "': '" + f[c] + "' is not a small non-negative integer");
      return static_cast<int>(v);
    };
    const int seg = small_integer(1);
    const int act = small_integer(2);
    if (act < 1 || act > 3) throw fail("action must be 1, 2 or 3");
    if (!t.segment.empty()) {
      if (seg != t.segment.back() && seg != t.segment.back() + 1) throw fail("segment must increase by one");
      if (seg == t.segment.back() && act != t.action.back()) throw fail("action changes inside a segment");
    } else if (seg != 0) {
      throw fail("first segment must be 0");
    }
    const std::string& ev = f[3];
    if (!(ev.empty() || ev == "LHS" || ev == "RHS" || ev == "LTO" || ev == "RTO"))
      throw fail("event must be LHS, RHS, LTO, RTO or empty");
    t.time.push_back(time);
    t.segment.push_back(seg);
    t.action.push_back(act);
    t.event.push_back(ev);
    t.pelvis_x.push_back(number(4));
    t.pelvis_y.push_back(number(5));
    t.pelvis_yaw.push_back(number(6));
    std::vector<double> q(ncol - kFixed);
    for (std::size_t c = kFixed; c < ncol; ++c) q[c - kFixed] = number(c);
    t.joints.push_back(std::move(q));
  }
  if (t.time.size() < 10) throw fail("fewer than 10 samples");
  // The task: one or more normal steps, then one shortened step, then standing.
  int last_action = 0;
  for (std::size_t s = 0; s < t.action.size(); ++s) {
    if (t.action[s] < last_action) throw DemoError(path + ": actions must be ordered 1...1, 2, 3");
    last_action = t.action[s];
  }
  if (t.action.front() != 1 || t.action.back() != 3) throw DemoError(path + ": a trial runs from action 1 to action 3");
  for (const char* key : {"start_distance_m", "object_depth_m"})
    if (!t.meta.count(key)) throw DemoError(path + ": missing metadata line '# " + std::string(key) + "=...'");
  return t;
}

std::vector<Trial> read_trials(const std::string& dir, int min_trials) {
  std::vector<std::string> files;
  DIR* d = ::opendir(dir.c_str());
  if (!d) throw DemoError(dir + ": cannot open directory");
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.rfind("trial", 0) == 0 && n.size() > 4 && n.substr(n.size() - 4) == ".csv") files.push_back(dir + "/" + n);
  }
  ::closedir(d);
  std::sort(files.begin(), files.end());
  if (static_cast<int>(files.size()) < min_trials)
    throw DemoError(dir + ": found " + std::to_string(files.size()) + " trial*.csv files, need at least " +
                    std::to_string(min_trials));
  std::vector<Trial> trials;
  for (const auto& f : files) trials.push_back(read_trial_csv(f));
  return trials;
}

}  // namespace walkreach::demos
