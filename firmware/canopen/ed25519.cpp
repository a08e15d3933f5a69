#include "firmware/canopen/ed25519.hpp"

#include <cstring>

namespace walkreach::canopen {
namespace {

using Fe = std::int64_t[16];

// ---- field GF(p), p = 2^255 - 19; limb i holds 16 bits of weight 2^(16 i) -------------
void fe_copy(std::int64_t* r, const std::int64_t* a) { std::memcpy(r, a, 16 * sizeof(std::int64_t)); }
void fe_set(std::int64_t* r, std::int64_t v) {
  std::memset(r, 0, 16 * sizeof(std::int64_t));
  r[0] = v;
}

// Propagates carries with floor division (values may be negative); 2^256 = 38 (mod p).
void fe_carry(std::int64_t* r) {
  for (int i = 0; i < 16; ++i) {
    const std::int64_t c = r[i] >> 16;  // arithmetic shift: floor(r / 2^16)
    r[i] -= c * 65536;
    if (i < 15) r[i + 1] += c;
    else r[0] += 38 * c;
  }
}

void fe_add(std::int64_t* r, const std::int64_t* a, const std::int64_t* b) {
  for (int i = 0; i < 16; ++i) r[i] = a[i] + b[i];
}
void fe_sub(std::int64_t* r, const std::int64_t* a, const std::int64_t* b) {
  for (int i = 0; i < 16; ++i) r[i] = a[i] - b[i];
}

void fe_mul(std::int64_t* r, const std::int64_t* a, const std::int64_t* b) {
  std::int64_t t[31] = {};
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) t[i + j] += a[i] * b[j];
  for (int i = 0; i < 15; ++i) t[i] += 38 * t[i + 16];
  for (int i = 0; i < 16; ++i) r[i] = t[i];
  fe_carry(r);
  fe_carry(r);
}

void fe_square(std::int64_t* r, const std::int64_t* a) { fe_mul(r, a, a); }

// r = a^e, e a 256-bit little-endian exponent (square and multiply, most significant first).
void fe_pow(std::int64_t* r, const std::int64_t* a, const std::uint8_t e[32]) {
  Fe c;
  fe_set(c, 1);
  for (int bit = 255; bit >= 0; --bit) {
    fe_square(c, c);
    if ((e[bit / 8] >> (bit % 8)) & 1) fe_mul(c, c, a);
  }
  fe_copy(r, c);
}

// Exponents, little-endian: p - 2 (inverse), (p - 5) / 8 (square root helper), (p - 1) / 4.
constexpr std::uint8_t kPminus2[32] = {0xEB, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                       0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                       0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F};
constexpr std::uint8_t kPminus5over8[32] = {0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                            0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                            0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F};
constexpr std::uint8_t kPminus1over4[32] = {0xFB, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                            0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                            0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x1F};
// The group order L = 2^252 + 27742317777372353535851937790883648493, little-endian.
constexpr std::uint8_t kOrder[32] = {0xED, 0xD3, 0xF5, 0x5C, 0x1A, 0x63, 0x12, 0x58, 0xD6, 0x9C, 0xF7,
                                     0xA2, 0xDE, 0xF9, 0xDE, 0x14, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x10};

void fe_invert(std::int64_t* r, const std::int64_t* a) { fe_pow(r, a, kPminus2); }

// Canonical 32-byte little-endian encoding in [0, p).
void fe_pack(std::uint8_t out[32], const std::int64_t* a) {
  Fe t;
  fe_copy(t, a);
  fe_carry(t);
  fe_carry(t);
  fe_carry(t);
  for (int pass = 0; pass < 2; ++pass) {  // t < 2^256 < 2p + 38: at most two subtractions of p
    Fe m;
    std::int64_t borrow = 0;
    for (int i = 0; i < 16; ++i) {
      const std::int64_t p_limb = i == 0 ? 0xFFED : (i == 15 ? 0x7FFF : 0xFFFF);
      m[i] = t[i] - p_limb - borrow;
      borrow = m[i] < 0 ? 1 : 0;
      m[i] += borrow * 65536;
    }
    if (borrow == 0) fe_copy(t, m);
  }
  for (int i = 0; i < 16; ++i) {
    out[2 * i] = static_cast<std::uint8_t>(t[i] & 0xFF);
    out[2 * i + 1] = static_cast<std::uint8_t>((t[i] >> 8) & 0xFF);
  }
}

void fe_unpack(std::int64_t* r, const std::uint8_t in[32]) {
  for (int i = 0; i < 16; ++i) r[i] = in[2 * i] | (static_cast<std::int64_t>(in[2 * i + 1]) << 8);
  r[15] &= 0x7FFF;
}

bool fe_equal(const std::int64_t* a, const std::int64_t* b) {
  std::uint8_t x[32], y[32];
  fe_pack(x, a);
  fe_pack(y, b);
  return std::memcmp(x, y, 32) == 0;
}

int fe_parity(const std::int64_t* a) {
  std::uint8_t x[32];
  fe_pack(x, a);
  return x[0] & 1;
}

// ---- points on -x^2 + y^2 = 1 + d x^2 y^2, extended coordinates (X:Y:Z:T), T = XY/Z ----
using Point = Ed25519Verifier::Point;

void point_identity(Point& p) {
  fe_set(p.x, 0);
  fe_set(p.y, 1);
  fe_set(p.z, 1);
  fe_set(p.t, 0);
}

// Unified addition (Hisil, Wong, Carter, Dawson 2008, "add-2008-hwcd-3"); also doubles.
void point_add(Point& r, const Point& p, const Point& q, const std::int64_t* d2) {
  Fe a, b, c, d, e, f, g, h, t;
  fe_sub(a, p.y, p.x);
  fe_sub(t, q.y, q.x);
  fe_mul(a, a, t);
  fe_add(b, p.y, p.x);
  fe_add(t, q.y, q.x);
  fe_mul(b, b, t);
  fe_mul(c, p.t, q.t);
  fe_mul(c, c, d2);
  fe_mul(d, p.z, q.z);
  fe_add(d, d, d);
  fe_sub(e, b, a);
  fe_sub(f, d, c);
  fe_add(g, d, c);
  fe_add(h, b, a);
  fe_mul(r.x, e, f);
  fe_mul(r.y, g, h);
  fe_mul(r.t, e, h);
  fe_mul(r.z, f, g);
}

// Decodes y with the sign of x in bit 255 (RFC 8032 5.1.3): non_canonical for y >= p or
// for x = 0 with the sign bit set, not_on_curve when (y^2 - 1) / (d y^2 + 1) has no root.
PointStatus point_decode(Point& p, const std::uint8_t in[32], const std::int64_t* d, const std::int64_t* sqrt_m1) {
  Fe y, u, v, v3, x, check, one;
  fe_unpack(y, in);
  std::uint8_t canonical[32];
  fe_pack(canonical, y);
  canonical[31] |= in[31] & 0x80;
  if (std::memcmp(canonical, in, 32) != 0) return PointStatus::non_canonical;  // y >= p
  fe_set(one, 1);
  fe_square(u, y);
  fe_mul(v, u, d);
  fe_sub(u, u, one);  // u = y^2 - 1
  fe_add(v, v, one);  // v = d y^2 + 1
  // x = u v^3 (u v^7)^((p - 5) / 8)
  fe_square(v3, v);
  fe_mul(v3, v3, v);
  fe_square(x, v3);
  fe_mul(x, x, v);
  fe_mul(x, x, u);
  fe_pow(x, x, kPminus5over8);
  fe_mul(x, x, v3);
  fe_mul(x, x, u);
  fe_square(check, x);
  fe_mul(check, check, v);
  if (!fe_equal(check, u)) {
    Fe minus_u;
    fe_set(minus_u, 0);
    fe_sub(minus_u, minus_u, u);
    if (!fe_equal(check, minus_u)) return PointStatus::not_on_curve;
    fe_mul(x, x, sqrt_m1);
  }
  const int sign = in[31] >> 7;
  Fe zero;
  fe_set(zero, 0);
  if (fe_equal(x, zero) && sign) return PointStatus::non_canonical;
  if (fe_parity(x) != sign) fe_sub(x, zero, x);
  fe_copy(p.x, x);
  fe_copy(p.y, y);
  fe_set(p.z, 1);
  fe_mul(p.t, x, y);
  return PointStatus::ok;
}

// [8]P is the identity exactly for the 8 points of the torsion subgroup (the curve's group
// is of order 8 L, L prime: every other point keeps a component of order L).
bool has_small_order(const Point& p, const std::int64_t* d2) {
  Point q = p;
  for (int i = 0; i < 3; ++i) point_add(q, q, q, d2);
  Fe zero;
  fe_set(zero, 0);
  return fe_equal(q.x, zero) && fe_equal(q.y, q.z);
}

// Decoding plus the small-order check.
PointStatus point_check(Point& p, const std::uint8_t in[32], const std::int64_t* d, const std::int64_t* d2,
                        const std::int64_t* sqrt_m1) {
  const PointStatus s = point_decode(p, in, d, sqrt_m1);
  if (s != PointStatus::ok) return s;
  return has_small_order(p, d2) ? PointStatus::small_order : PointStatus::ok;
}

// d = -121665 / 121666, 2d, sqrt(-1) = 2^((p - 1) / 4).
void curve_constants(std::int64_t* d, std::int64_t* d2, std::int64_t* sqrt_m1) {
  Fe num, den, two;
  fe_set(num, 0);
  num[0] = -121665;
  fe_set(den, 121666);
  fe_invert(den, den);
  fe_mul(d, num, den);
  fe_add(d2, d, d);
  fe_set(two, 2);
  fe_pow(sqrt_m1, two, kPminus1over4);
}

void point_encode(std::uint8_t out[32], const Point& p) {
  Fe zi, x, y;
  fe_invert(zi, p.z);
  fe_mul(x, p.x, zi);
  fe_mul(y, p.y, zi);
  fe_pack(out, y);
  out[31] ^= static_cast<std::uint8_t>(fe_parity(x) << 7);
}

// ---- scalars mod L --------------------------------------------------------------------
// a < b for 32-byte little-endian numbers.
bool less_than(const std::uint8_t* a, const std::uint8_t* b) {
  for (int i = 31; i >= 0; --i) {
    if (a[i] != b[i]) return a[i] < b[i];
  }
  return false;
}

// r = x mod L for a 64-byte little-endian x: bitwise long division (r < 2L < 2^254).
void reduce_mod_order(std::uint8_t r[32], const std::uint8_t x[64]) {
  std::uint32_t acc[9] = {};  // 288 bits
  std::uint32_t order[9] = {};
  for (int i = 0; i < 32; ++i) order[i / 4] |= static_cast<std::uint32_t>(kOrder[i]) << (8 * (i % 4));
  for (int bit = 511; bit >= 0; --bit) {
    std::uint32_t carry = (x[bit / 8] >> (bit % 8)) & 1u;
    for (int i = 0; i < 9; ++i) {
      const std::uint32_t next = acc[i] >> 31;
      acc[i] = (acc[i] << 1) | carry;
      carry = next;
    }
    bool ge = true;  // acc >= order ?
    for (int i = 8; i >= 0; --i) {
      if (acc[i] != order[i]) {
        ge = acc[i] > order[i];
        break;
      }
    }
    if (ge) {
      std::uint64_t borrow = 0;
      for (int i = 0; i < 9; ++i) {
        const std::uint64_t d = static_cast<std::uint64_t>(acc[i]) - order[i] - borrow;
        acc[i] = static_cast<std::uint32_t>(d);
        borrow = (d >> 63) & 1u;
      }
    }
  }
  for (int i = 0; i < 32; ++i) r[i] = static_cast<std::uint8_t>(acc[i / 4] >> (8 * (i % 4)));
}

// The refusal for a point status, `first` the non_canonical value of the key's or R's
// three (non_canonical, not_on_curve, small_order follow each other).
static_assert(static_cast<int>(PointStatus::non_canonical) == 1 && static_cast<int>(PointStatus::small_order) == 3 &&
                  static_cast<int>(VerifyStatus::key_small_order) == static_cast<int>(VerifyStatus::key_non_canonical) + 2 &&
                  static_cast<int>(VerifyStatus::r_small_order) == static_cast<int>(VerifyStatus::r_non_canonical) + 2,
              "refusal() maps PointStatus onto VerifyStatus by offset");
VerifyStatus refusal(PointStatus s, VerifyStatus first) {
  return static_cast<VerifyStatus>(static_cast<int>(first) + static_cast<int>(s) - 1);
}

constexpr std::size_t kHashChunk = 16 * 1024;  // bytes hashed per step()
constexpr int kBitsPerStep = 32;

}  // namespace

const char* name(PointStatus s) {
  switch (s) {
    case PointStatus::ok: return "ok";
    case PointStatus::non_canonical: return "non_canonical";
    case PointStatus::not_on_curve: return "not_on_curve";
    case PointStatus::small_order: return "small_order";
  }
  return "unknown";
}

const char* describe(PointStatus s) {
  switch (s) {
    case PointStatus::ok: return "a canonical encoding of a curve point of large order";
    case PointStatus::non_canonical:
      return "non-canonical encoding (y >= p, or x = 0 with the sign bit set)";
    case PointStatus::not_on_curve: return "not a point on the curve";
    case PointStatus::small_order:
      return "a point of small order (order 1, 2, 4 or 8): signatures under it can be forged without a secret key";
  }
  return "unknown";
}

PointStatus check_public_key(const std::uint8_t key[32]) {
  Fe d, d2, sqrt_m1;
  curve_constants(d, d2, sqrt_m1);
  Point p;
  return point_check(p, key, d, d2, sqrt_m1);
}

const char* name(VerifyStatus s) {
  switch (s) {
    case VerifyStatus::pending: return "pending";
    case VerifyStatus::valid: return "valid";
    case VerifyStatus::invalid: return "invalid";
    case VerifyStatus::s_out_of_range: return "s_out_of_range";
    case VerifyStatus::key_non_canonical: return "key_non_canonical";
    case VerifyStatus::key_not_on_curve: return "key_not_on_curve";
    case VerifyStatus::key_small_order: return "key_small_order";
    case VerifyStatus::r_non_canonical: return "r_non_canonical";
    case VerifyStatus::r_not_on_curve: return "r_not_on_curve";
    case VerifyStatus::r_small_order: return "r_small_order";
  }
  return "unknown";
}

void Ed25519Verifier::begin(const std::uint8_t public_key[32], const std::uint8_t signature[64],
                            const std::uint8_t* message, std::size_t size) {
  std::memcpy(key_, public_key, 32);
  std::memcpy(signature_, signature, 64);
  message_ = message;
  size_ = size;
  hashed_ = 0;
  phase_ = Phase::constants;
  status_ = VerifyStatus::pending;
  bit_ = 255;
}

VerifyStatus Ed25519Verifier::step() {
  switch (phase_) {
    case Phase::constants: {
      curve_constants(d_, d2_, sqrt_m1_);
      if (!less_than(signature_ + 32, kOrder)) {  // S >= L: malleable, refused
        phase_ = Phase::done;
        return status_ = VerifyStatus::s_out_of_range;
      }
      phase_ = Phase::base_point;
      return status_;
    }
    case Phase::base_point: {
      // B: y = 4/5, x even (RFC 8032 5.1).
      Fe four, five, y;
      fe_set(four, 4);
      fe_set(five, 5);
      fe_invert(five, five);
      fe_mul(y, four, five);
      std::uint8_t encoded[32];
      fe_pack(encoded, y);
      if (point_decode(base_, encoded, d_, sqrt_m1_) != PointStatus::ok) {
        phase_ = Phase::done;
        return status_ = VerifyStatus::invalid;
      }
      phase_ = Phase::decode_key;
      return status_;
    }
    case Phase::decode_key: {
      // The key first, then R; each refused for its encoding, the curve or a small order.
      Point key;
      Point r;
      const PointStatus key_status = point_check(key, key_, d_, d2_, sqrt_m1_);
      if (key_status != PointStatus::ok) {
        phase_ = Phase::done;
        return status_ = refusal(key_status, VerifyStatus::key_non_canonical);
      }
      const PointStatus r_status = point_check(r, signature_, d_, d2_, sqrt_m1_);
      if (r_status != PointStatus::ok) {
        phase_ = Phase::done;
        return status_ = refusal(r_status, VerifyStatus::r_non_canonical);
      }
      Fe zero;
      fe_set(zero, 0);
      fe_sub(minus_key_.x, zero, key.x);
      fe_copy(minus_key_.y, key.y);
      fe_copy(minus_key_.z, key.z);
      fe_sub(minus_key_.t, zero, key.t);
      sha_.reset();
      sha_.update(signature_, 32);  // R
      sha_.update(key_, 32);        // A
      phase_ = Phase::hash;
      return status_;
    }
    case Phase::hash: {
      const std::size_t n = size_ - hashed_ < kHashChunk ? size_ - hashed_ : kHashChunk;
      if (n > 0) sha_.update(message_ + hashed_, n);
      hashed_ += n;
      if (hashed_ == size_) {
        std::uint8_t digest[64];
        sha_.finish(digest);
        reduce_mod_order(h_, digest);
        point_identity(acc_);
        bit_ = 255;
        phase_ = Phase::multiply;
      }
      return status_;
    }
    case Phase::multiply: {
      // acc = [S]B + [h](-A), both scalars scanned together from the top bit.
      const std::uint8_t* s = signature_ + 32;
      for (int k = 0; k < kBitsPerStep && bit_ >= 0; ++k, --bit_) {
        point_add(acc_, acc_, acc_, d2_);
        if ((s[bit_ / 8] >> (bit_ % 8)) & 1) point_add(acc_, acc_, base_, d2_);
        if ((h_[bit_ / 8] >> (bit_ % 8)) & 1) point_add(acc_, acc_, minus_key_, d2_);
      }
      if (bit_ < 0) phase_ = Phase::compare;
      return status_;
    }
    case Phase::compare: {
      std::uint8_t encoded[32];
      point_encode(encoded, acc_);
      phase_ = Phase::done;
      return status_ = std::memcmp(encoded, signature_, 32) == 0 ? VerifyStatus::valid : VerifyStatus::invalid;
    }
    case Phase::done: return status_;
  }
  return status_;
}

VerifyStatus Ed25519Verifier::run() {
  while (step() == VerifyStatus::pending) {
  }
  return status_;
}

}  // namespace walkreach::canopen
