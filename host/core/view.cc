// SPDX-License-Identifier: MIT
#include "host/core/view.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "host/core/error.h"
#include "host/core/strings.h"
#include "host/core/volume.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace vrc::host {
namespace {

constexpr double kPi = 3.14159265358979323846;

int32_t Q16Round(double x) {
  // std::round: half away from zero, as the contract says.
  return static_cast<int32_t>(std::round(x * 65536.0));
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ParseInt(const std::string& s, int64_t* out) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *out = v;
  return true;
}

std::string VecString(const Q16Vec& v) {
  return std::to_string(v[0]) + "," + std::to_string(v[1]) + "," + std::to_string(v[2]);
}

// The min and max of c . w over the eight corners c of [lo, hi]^3 (inclusive
// integer voxel coordinates): per axis the smaller and larger of lo w, hi w.
void CornerRange(const Q16Vec& w, const BBox& box, int64_t* mn, int64_t* mx) {
  *mn = 0;
  *mx = 0;
  for (int a = 0; a < 3; ++a) {
    const int64_t p = int64_t{box.lo[a]} * w[a];
    const int64_t q = (int64_t{box.hi[a]} - 1) * w[a];
    *mn += std::min(p, q);
    *mx += std::max(p, q);
  }
}

}  // namespace

std::string ViewBasis::ToString() const {
  return VecString(u) + "," + VecString(v) + "," + VecString(d);
}

ViewBasis BasisFromAngles(double az, double el, const std::string& option) {
  if (!std::isfinite(az) || !std::isfinite(el)) {
    throw UsageError(option + ": angles must be finite numbers");
  }
  const double a = az * kPi / 180.0, e = el * kPi / 180.0;
  const double ca = std::cos(a), sa = std::sin(a), ce = std::cos(e), se = std::sin(e);
  ViewBasis b;
  b.u = {Q16Round(ca), 0, Q16Round(-sa)};
  b.v = {Q16Round(sa * se), Q16Round(ce), Q16Round(ca * se)};
  b.d = {Q16Round(sa * ce), Q16Round(-se), Q16Round(ca * ce)};
  return b;
}

ViewBasis ParseView(const std::string& s, const std::string& option) {
  const auto f = SplitCommas(s);
  double az = 0, el = 0;
  if (f.size() != 2 || !ParseDouble(f[0], &az) || !ParseDouble(f[1], &el)) {
    throw UsageError(option + " '" + s + "': expected AZ,EL in degrees (two finite numbers)");
  }
  return BasisFromAngles(az, el, option);
}

ViewBasis ParseBasis(const std::string& s, const std::string& option) {
  const auto f = SplitCommas(s);
  if (f.size() != 9) {
    throw UsageError(option + " '" + s + "': expected nine integers Ux,Uy,Uz,Vx,Vy,Vz,Dx,Dy,Dz");
  }
  ViewBasis b;
  Q16Vec* vecs[3] = {&b.u, &b.v, &b.d};
  for (int i = 0; i < 9; ++i) {
    int64_t x = 0;
    if (!ParseInt(f[i], &x)) {
      throw UsageError(option + " '" + s + "': component " + std::to_string(i + 1) + " '" +
                  f[i] + "' is not an integer");
    }
    if (x < -kQ16 || x > kQ16) {
      throw UsageError(option + " '" + s + "': component " + std::to_string(i + 1) + " " +
                  f[i] + " is outside -65536..65536");
    }
    (*vecs[i / 3])[i % 3] = static_cast<int32_t>(x);
  }
  CheckBasis(b, option);
  return b;
}

void CheckBasis(const ViewBasis& b, const std::string& option) {
  const std::pair<const char*, const Q16Vec*> vecs[3] = {{"U", &b.u}, {"V", &b.v}, {"D", &b.d}};
  for (const auto& [name, v] : vecs) {
    for (int32_t c : *v) {
      if (c < -kQ16 || c > kQ16) {
        throw UsageError(option + " " + name + " = (" + VecString(*v) +
                    "): a component is outside -65536..65536");
      }
    }
    if ((*v)[0] == 0 && (*v)[1] == 0 && (*v)[2] == 0) {
      throw UsageError(option + " " + name + " = (0,0,0): a zero-length vector");
    }
  }
  // Exact integers: components are at most 2^16, so U x V is below 2^33.
  auto cross = [](const Q16Vec& a, const Q16Vec& c) {
    return std::array<int64_t, 3>{int64_t{a[1]} * c[2] - int64_t{a[2]} * c[1],
                                  int64_t{a[2]} * c[0] - int64_t{a[0]} * c[2],
                                  int64_t{a[0]} * c[1] - int64_t{a[1]} * c[0]};
  };
  const std::array<int64_t, 3> uv = cross(b.u, b.v);
  if (uv[0] == 0 && uv[1] == 0 && uv[2] == 0) {
    throw Error(option + " U = (" + VecString(b.u) + "), V = (" + VecString(b.v) +
                "): parallel; the image would be a line");
  }
  // (U x V) . D is below 2^51.
  if (uv[0] * b.d[0] + uv[1] * b.d[1] + uv[2] * b.d[2] == 0) {
    throw Error(option + " D = (" + VecString(b.d) +
                "): lies in the plane of U and V; the rays would not cross the image");
  }
}

std::optional<AxisView> AsAxisView(const ViewBasis& b) {
  if (b.extent_u() != b.u || b.extent_v() != b.v || b.extent_d() != b.d) return std::nullopt;
  // The one axis a vector lies on, +-65536 there; -1 when it is no such vector.
  const auto axis_of = [](const Q16Vec& w, int* sign) {
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (w[a] == 0) continue;
      if (axis >= 0 || (w[a] != kQ16 && w[a] != -kQ16)) return -1;
      axis = a;
      *sign = w[a] > 0 ? 1 : -1;
    }
    return axis;
  };
  AxisView v;
  int d_sign = 1;
  v.u_axis = axis_of(b.u, &v.u_sign);
  v.v_axis = axis_of(b.v, &v.v_sign);
  const int d_axis = axis_of(b.d, &d_sign);
  if (v.u_axis < 0 || v.v_axis < 0 || d_axis < 0 || v.u_axis == v.v_axis ||
      v.u_axis == d_axis || v.v_axis == d_axis) {
    return std::nullopt;
  }
  v.dir = Direction{d_axis, d_sign < 0};
  return v;
}

ViewBasis DirBasis(Direction dir) {
  ViewBasis b;
  b.u = {0, 0, 0};
  b.v = {0, 0, 0};
  b.d = {0, 0, 0};
  b.u[dir.u_axis()] = static_cast<int32_t>(kQ16);
  b.v[dir.v_axis()] = static_cast<int32_t>(kQ16);
  b.d[dir.axis] = static_cast<int32_t>(dir.negative ? -kQ16 : kQ16);
  return b;
}

ViewGeometry::ViewGeometry(const Volume& vol, const ViewBasis& basis, const BBox& box)
    : basis_(basis), box_(box) {
  CheckBasis(basis);
  if (box.empty()) throw Error("view: the bounding box is empty");
  for (int a = 0; a < 3; ++a) {
    if (box.hi[a] > vol.dim(a)) throw Error("view: the bounding box is outside the volume");
    lo_q_[a] = int64_t{box.lo[a]} * kQ16;
    hi_q_[a] = (int64_t{box.hi[a]} - 1) * kQ16;
  }
  int64_t mn = 0, mx = 0;
  // A world view's extents use its extent vectors (DATAPATH.md "World-space views").
  CornerRange(basis.extent_u(), box, &mn, &mx);
  u_lo_ = CeilDiv(mn, kQ16);
  const int64_t u_hi = FloorDiv(mx, kQ16);
  CornerRange(basis.extent_v(), box, &mn, &mx);
  v_lo_ = CeilDiv(mn, kQ16);
  const int64_t v_hi = FloorDiv(mx, kQ16);
  CornerRange(basis.extent_d(), box, &mn, &mx);
  k_lo_ = CeilDiv(mn, kQ16);
  k_hi_ = FloorDiv(mx, kQ16);
  const int64_t w = u_hi - u_lo_ + 1, h = v_hi - v_lo_ + 1;
  if (w > kMaxViewExtent || h > kMaxViewExtent) {
    throw Error("view: the image would be " + std::to_string(w) + " x " + std::to_string(h) +
                " pixels, above the limit of " + std::to_string(kMaxViewExtent) + " a side");
  }
  if (w <= 0 || h <= 0 || k_hi_ < k_lo_) {
    throw Error("view: the bounding box " + BBoxString(box) + " projects to no pixel of the view " +
                basis.ToString());
  }
  width_ = static_cast<uint32_t>(w);
  height_ = static_cast<uint32_t>(h);
}

bool ViewGeometry::RayRange(uint32_t i, uint32_t j, int64_t* k_first, int64_t* k_last) const {
  int64_t first = k_lo_, last = k_hi_;
  for (int a = 0; a < 3; ++a) {
    const int64_t base = (u_lo_ + i) * basis_.u[a] + (v_lo_ + j) * basis_.v[a];
    const int64_t d = basis_.d[a];
    // lo_q <= base + k d <= hi_q
    if (d == 0) {
      if (base < lo_q_[a] || base > hi_q_[a]) return false;
    } else if (d > 0) {
      first = std::max(first, CeilDiv(lo_q_[a] - base, d));
      last = std::min(last, FloorDiv(hi_q_[a] - base, d));
    } else {
      // Dividing by d < 0 flips both bounds: base - hi_q <= k |d| <= base - lo_q.
      first = std::max(first, CeilDiv(base - hi_q_[a], -d));
      last = std::min(last, FloorDiv(base - lo_q_[a], -d));
    }
  }
  if (first > last) return false;
  *k_first = first;
  *k_last = last;
  return true;
}

namespace {

// floor(N / m) for N = n0, n0 + delta, n0 + 2 delta, ... (m > 0), exactly,
// one addition and a compare a step: q and the remainder r in [0, m).
class FloorSteps {
 public:
  FloorSteps() = default;
  FloorSteps(int64_t n0, int64_t delta, int64_t m)
      : m_(m), q_(FloorDiv(n0, m)), r_(n0 - q_ * m), dq_(FloorDiv(delta, m)),
        dr_(delta - dq_ * m) {}
  int64_t floor() const { return q_; }
  int64_t rem() const { return r_; }
  int64_t modulus() const { return m_; }
  // Moved to quotient q, remainder r (0 <= r < m) of the same steps.
  void Set(int64_t q, int64_t r) {
    q_ = q;
    r_ = r;
  }
  int64_t ceil() const { return q_ + (r_ != 0 ? 1 : 0); }
  void Next() {
    q_ += dq_;
    r_ += dr_;
    if (r_ >= m_) {
      r_ -= m_;
      ++q_;
    }
  }

 private:
  int64_t m_ = 1, q_ = 0, r_ = 0, dq_ = 0, dr_ = 0;
};

}  // namespace

namespace {

// RowRanges' bounds of the axes whose D component is not 0, all in one pass
// over the pixels (kN of them: a view along no axis has three), so that
// each pixel's first and last are stored once, not read and stored again
// an axis at a time (0.7 of the time).
template <int kN>
void SteppedRanges(FloorSteps* lo, FloorSteps* hi, int64_t k_lo, int64_t k_hi, uint32_t n,
                   int64_t* first, int64_t* last) {
  for (uint32_t i = 0; i < n; ++i) {
    int64_t f = k_lo, l = k_hi;
    for (int a = 0; a < kN; ++a) {
      f = std::max(f, lo[a].ceil());
      l = std::min(l, hi[a].floor());
      lo[a].Next();
      hi[a].Next();
    }
    first[i] = f;
    last[i] = l;
  }
}

#if defined(__x86_64__)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_epi32(), which
// its own -Wmaybe-uninitialized then reports at every use once inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define VRC_VIEW_ROWS512 __attribute__((target("avx2,avx512f")))
// SteppedRanges eight pixels a vector: each lane's quotient and remainder
// start from the scalar steps' at its pixel and step eight pixels at a time
// (the same integers: FloorSteps with delta 8 delta). The pixels from n
// rounded down to 8 on are the scalar steps' (continued from there).
template <int kN>
VRC_VIEW_ROWS512 void SteppedRanges8(FloorSteps* lo, FloorSteps* hi, int64_t k_lo,
                                     int64_t k_hi, uint32_t n, int64_t* first,
                                     int64_t* last) {
  const uint32_t n8 = n & ~7u;
  if (n8 == 0) return SteppedRanges<kN>(lo, hi, k_lo, k_hi, n, first, last);
  __m512i q[2 * kN], r[2 * kN], dq[2 * kN], dr[2 * kN], m[2 * kN];
  for (int a = 0; a < 2 * kN; ++a) {
    FloorSteps& f = a < kN ? lo[a] : hi[a - kN];
    alignas(64) int64_t qs[8], rs[8];
    for (int l = 0; l < 8; ++l) {
      qs[l] = f.floor();
      rs[l] = f.rem();
      f.Next();
    }
    // f is now at pixel 8: its quotient and remainder less pixel 0's are
    // the steps of 8 (q8 = q(8) - q(0) with the remainder's carry taken).
    int64_t d8 = f.floor() - qs[0], e8 = f.rem() - rs[0];
    const int64_t mm = f.modulus();
    if (e8 < 0) {
      e8 += mm;
      --d8;
    }
    q[a] = _mm512_load_si512(qs);
    r[a] = _mm512_load_si512(rs);
    dq[a] = _mm512_set1_epi64(d8);
    dr[a] = _mm512_set1_epi64(e8);
    m[a] = _mm512_set1_epi64(mm);
  }
  const __m512i one = _mm512_set1_epi64(1);
  for (uint32_t i = 0; i < n8; i += 8) {
    __m512i f = _mm512_set1_epi64(k_lo), l = _mm512_set1_epi64(k_hi);
    for (int a = 0; a < 2 * kN; ++a) {
      if (a < kN) {
        // ceil: q + (r != 0).
        const __mmask8 up = _mm512_test_epi64_mask(r[a], r[a]);
        f = _mm512_max_epi64(f, _mm512_mask_add_epi64(q[a], up, q[a], one));
      } else {
        l = _mm512_min_epi64(l, q[a]);
      }
      r[a] = _mm512_add_epi64(r[a], dr[a]);
      const __mmask8 wrap = _mm512_cmpge_epi64_mask(r[a], m[a]);
      q[a] = _mm512_mask_add_epi64(_mm512_add_epi64(q[a], dq[a]), wrap,
                                   _mm512_add_epi64(q[a], dq[a]), one);
      r[a] = _mm512_mask_sub_epi64(r[a], wrap, r[a], m[a]);
    }
    _mm512_storeu_si512(first + i, f);
    _mm512_storeu_si512(last + i, l);
  }
  if (n8 == n) return;
  // The scalar steps from pixel n8 on: lane 0's values there.
  alignas(64) int64_t qs[8], rs[8];
  for (int a = 0; a < 2 * kN; ++a) {
    _mm512_store_si512(qs, q[a]);
    _mm512_store_si512(rs, r[a]);
    (a < kN ? lo[a] : hi[a - kN]).Set(qs[0], rs[0]);
  }
  SteppedRanges<kN>(lo, hi, k_lo, k_hi, n - n8, first + n8, last + n8);
}

#pragma GCC diagnostic pop

bool HaveAvx512() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return have;
}
#endif

}  // namespace

uint64_t ViewGeometry::RowRanges(uint32_t i0, uint32_t n, uint32_t j,
                                 int64_t* first, int64_t* last) const {
  // As RayRange: d > 0: lo_q - base <= k d <= hi_q - base; d < 0:
  // base - hi_q <= k |d| <= base - lo_q.
  std::array<FloorSteps, 3> lo{}, hi{};
  int stepped = 0;
  for (int a = 0; a < 3; ++a) {
    const int64_t base = (u_lo_ + i0) * basis_.u[a] + (v_lo_ + j) * basis_.v[a];
    const int64_t du = basis_.u[a];
    const int64_t d = basis_.d[a];
    if (d == 0) continue;
    const bool pos = d > 0;
    const int64_t m = pos ? d : -d;
    lo[stepped] = FloorSteps(pos ? lo_q_[a] - base : base - hi_q_[a], pos ? -du : du, m);
    hi[stepped] = FloorSteps(pos ? hi_q_[a] - base : base - lo_q_[a], pos ? -du : du, m);
    ++stepped;
  }
#if defined(__x86_64__)
  if (HaveAvx512()) {
    switch (stepped) {
      case 3: SteppedRanges8<3>(lo.data(), hi.data(), k_lo_, k_hi_, n, first, last); break;
      case 2: SteppedRanges8<2>(lo.data(), hi.data(), k_lo_, k_hi_, n, first, last); break;
      default: SteppedRanges8<1>(lo.data(), hi.data(), k_lo_, k_hi_, n, first, last); break;
    }
  } else
#endif
  {
    switch (stepped) {
      case 3: SteppedRanges<3>(lo.data(), hi.data(), k_lo_, k_hi_, n, first, last); break;
      case 2: SteppedRanges<2>(lo.data(), hi.data(), k_lo_, k_hi_, n, first, last); break;
      default: SteppedRanges<1>(lo.data(), hi.data(), k_lo_, k_hi_, n, first, last); break;
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (basis_.d[a] != 0) continue;
    // Inside on this axis or never.
    const int64_t base = (u_lo_ + i0) * basis_.u[a] + (v_lo_ + j) * basis_.v[a];
    const int64_t du = basis_.u[a];
    for (uint32_t i = 0; i < n; ++i) {
      const int64_t b = base + i * du;
      if (b < lo_q_[a] || b > hi_q_[a]) last[i] = first[i] - 1;
    }
  }
  uint64_t inside = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (first[i] <= last[i]) inside += static_cast<uint64_t>(last[i] - first[i] + 1);
  }
  return inside;
}

uint64_t ViewGeometry::SamplesInside() const {
  uint64_t n = 0;
  std::vector<int64_t> first(width_), last(width_);
  for (uint32_t j = 0; j < height_; ++j) {
    n += RowRanges(0, width_, j, first.data(), last.data());
  }
  return n;
}

uint16_t TrilinearSample(const Volume& vol, const Q16Point& p) {
  uint32_t c0[3], c1[3];
  uint64_t w0[3], w1[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = static_cast<uint32_t>(p[a] >> 16);
    c1[a] = std::min(c0[a] + 1, vol.dim(a) - 1);
    const uint64_t f = static_cast<uint64_t>((p[a] >> 8) & 255);
    w0[a] = 256 - f;
    w1[a] = f;
  }
  uint64_t sum = 0;
  for (int c = 0; c < 2; ++c) {
    const uint32_t z = c ? c1[2] : c0[2];
    const uint64_t wz = c ? w1[2] : w0[2];
    for (int b = 0; b < 2; ++b) {
      const uint32_t y = b ? c1[1] : c0[1];
      const uint64_t wyz = (b ? w1[1] : w0[1]) * wz;
      sum += w0[0] * wyz * vol.at(c0[0], y, z) + w1[0] * wyz * vol.at(c1[0], y, z);
    }
  }
  return static_cast<uint16_t>((sum + (uint64_t{1} << 23)) >> 24);
}

double TrilinearExact(const Volume& vol, const Q16Point& p) {
  uint32_t c0[3], c1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = static_cast<uint32_t>(p[a] >> 16);
    c1[a] = std::min(c0[a] + 1, vol.dim(a) - 1);
    f[a] = static_cast<double>(p[a] & 0xffff) / 65536.0;
  }
  double sum = 0;
  for (int c = 0; c < 2; ++c) {
    const uint32_t z = c ? c1[2] : c0[2];
    const double wz = c ? f[2] : 1 - f[2];
    for (int b = 0; b < 2; ++b) {
      const uint32_t y = b ? c1[1] : c0[1];
      const double wyz = (b ? f[1] : 1 - f[1]) * wz;
      sum += wyz * ((1 - f[0]) * vol.at(c0[0], y, z) + f[0] * vol.at(c1[0], y, z));
    }
  }
  return sum;
}

std::optional<ViewBasis> ParseViewOptions(const std::string& view, const std::string& basis,
                                          bool dir_given, const std::string& dir) {
  if (!view.empty() && !basis.empty()) {
    throw UsageError("--view '" + view + "': give --view or --basis, not both");
  }
  if (view.empty() && basis.empty()) return std::nullopt;
  const std::string opt = view.empty() ? "--basis" : "--view";
  if (dir_given) {
    throw UsageError(opt + " '" + (view.empty() ? basis : view) + "': --dir " + dir +
                      " is a view direction too; give one of them");
  }
  return view.empty() ? ParseBasis(basis, "--basis") : ParseView(view, "--view");
}

}  // namespace vrc::host
