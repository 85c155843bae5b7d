// SPDX-License-Identifier: MIT
// Any view direction, resampled to the integer: docs/DATAPATH.md
// "Any view direction". A view is three Q16 vectors (65536 = 1.0): D the
// rays' direction, U the image's columns, V its rows. The host resamples the
// volume at each ray's sample points (trilinear, in integers) and hands the
// datapath one 16-bit value a sample, as it hands it a voxel on the six axes.
#ifndef VRC_HOST_CORE_VIEW_H_
#define VRC_HOST_CORE_VIEW_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "host/core/geometry.h"

namespace vrc::host {

class Volume;

inline constexpr int64_t kQ16 = 65536;
// The largest image side a view may make (a huge box at an angle): refused
// before anything is allocated.
inline constexpr int64_t kMaxViewExtent = 16384;

using Q16Vec = std::array<int32_t, 3>;
using Q16Point = std::array<int64_t, 3>;

struct ViewBasis {
  Q16Vec u = {65536, 0, 0};
  Q16Vec v = {0, 65536, 0};
  Q16Vec d = {0, 0, 65536};
  // A world-space view of a non-cubic volume (docs/DATAPATH.md "World-space views"): the
  // extent vectors EU, EV, ED that stand for U, V, D in the image's and the
  // sample range's extents. False: U, V, D themselves (the contract).
  bool world = false;
  Q16Vec eu{}, ev{}, ed{};
  const Q16Vec& extent_u() const { return world ? eu : u; }
  const Q16Vec& extent_v() const { return world ? ev : v; }
  const Q16Vec& extent_d() const { return world ? ed : d; }
  bool operator==(const ViewBasis& o) const {
    return u == o.u && v == o.v && d == o.d && world == o.world &&
           (!world || (eu == o.eu && ev == o.ev && ed == o.ed));
  }
  // "Ux,Uy,Uz,Vx,Vy,Vz,Dx,Dy,Dz", the form --basis takes.
  std::string ToString() const;
};

// The contract's basis of azimuth `az` and elevation `el` (degrees):
// computed in double precision, each component times 65536 rounded half
// away from zero. Throws Error naming `option` if an angle is not finite.
ViewBasis BasisFromAngles(double az, double el, const std::string& option = "--view");

// Parses "AZ,EL" (degrees, any finite numbers) into BasisFromAngles.
ViewBasis ParseView(const std::string& s, const std::string& option = "--view");
// Parses nine integers "Ux,Uy,Uz,Vx,Vy,Vz,Dx,Dy,Dz" and checks them.
ViewBasis ParseBasis(const std::string& s, const std::string& option = "--basis");
// Throws Error naming `option` and the value when a vector is zero or a
// component lies outside -65536..65536.
void CheckBasis(const ViewBasis& b, const std::string& option = "--basis");

// Any view direction from --view AZ,EL or --basis (nine Q16 integers; empty
// where a command has no --basis): each excludes the other and a --dir the
// user gave (`dir_given`). None given: no view (the --dir render). Throws
// Error naming the option and its value.
std::optional<ViewBasis> ParseViewOptions(const std::string& view, const std::string& basis,
                                          bool dir_given, const std::string& dir);

// A view along an axis: U, V and D each +-65536 on one axis, the three axes
// different (a signed permutation), and its extents U, V, D themselves (a
// world view's extent vectors equal to them). Every sample point of such a
// view is a voxel (docs/DATAPATH.md "The trilinear value": the fractions
// vanish, the value is the voxel), so its rays are those of --dir `dir`,
// sample for sample in the same order, and pixel (i, j) of the view is the
// ray through the voxel coordinates u_sign (u_lo + i) on u_axis and
// v_sign (v_lo + j) on v_axis.
struct AxisView {
  Direction dir;
  int u_axis = 0, v_axis = 1;
  int u_sign = 1, v_sign = 1;
};
// The axis view `b` is, or none when it is not one.
std::optional<AxisView> AsAxisView(const ViewBasis& b);

// The basis of an axis direction: U and V +65536 on the axes of the --dir
// image's columns and rows, D +-65536 along the rays. Its render through the
// view path equals the --dir render of `dir`, integer for integer (the
// AxisView above, with both signs +1).
ViewBasis DirBasis(Direction dir);

// Floor and ceiling of a / b for b > 0, exact for negative a.
inline int64_t FloorDiv(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}
inline int64_t CeilDiv(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && a > 0) ? q + 1 : q;
}

// The image and the sample points of one view of one box.
class ViewGeometry {
 public:
  // Throws Error when the box projects to no pixel, or to an image wider
  // or taller than kMaxViewExtent (before anything is allocated).
  ViewGeometry(const Volume& vol, const ViewBasis& basis, const BBox& box);

  const ViewBasis& basis() const { return basis_; }
  const BBox& box() const { return box_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  int64_t u_lo() const { return u_lo_; }
  int64_t v_lo() const { return v_lo_; }
  int64_t k_lo() const { return k_lo_; }
  int64_t k_hi() const { return k_hi_; }
  uint64_t pixels() const { return uint64_t{width_} * height_; }

  // The Q16 point of sample k of pixel (i, j):
  // (u_lo + i) U + (v_lo + j) V + k D, exactly.
  Q16Point Point(uint32_t i, uint32_t j, int64_t k) const {
    Q16Point p;
    for (int a = 0; a < 3; ++a) {
      p[a] = (u_lo_ + i) * basis_.u[a] + (v_lo_ + j) * basis_.v[a] + k * basis_.d[a];
    }
    return p;
  }
  // Whether a point lies in the box: lo * 65536 <= P <= (hi - 1) * 65536.
  bool Inside(const Q16Point& p) const {
    for (int a = 0; a < 3; ++a) {
      if (p[a] < lo_q_[a] || p[a] > hi_q_[a]) return false;
    }
    return true;
  }
  // The samples of pixel (i, j) that are inside, k_first .. k_last in
  // visiting order (one interval: a line through a box). False when none.
  // Exactly the k in k_lo .. k_hi for which Inside(Point(i, j, k)) holds.
  bool RayRange(uint32_t i, uint32_t j, int64_t* k_first, int64_t* k_last) const;
  // RayRange of the pixels i0 .. i0 + n - 1 of row j (i0 + n <= width()),
  // into first[0 .. n - 1] and last[0 .. n - 1]; first > last where a
  // pixel has none. The same integers, stepped along the row without a
  // division a pixel. Returns the number of inside samples among them.
  uint64_t RowRanges(uint32_t i0, uint32_t n, uint32_t j, int64_t* first,
                     int64_t* last) const;
  // The number of inside samples over the whole image.
  uint64_t SamplesInside() const;

 private:
  ViewBasis basis_;
  BBox box_;
  int64_t u_lo_ = 0, v_lo_ = 0, k_lo_ = 0, k_hi_ = 0;
  uint32_t width_ = 0, height_ = 0;
  Q16Point lo_q_{}, hi_q_{};
};

// The contract's trilinear value at an inside point: on each axis
// x0 = P >> 16, f = (P >> 8) & 255, x1 = min(x0 + 1, N - 1), weights 256 - f
// and f; s = (sum of the eight weight products times voxels + 2^23) >> 24.
uint16_t TrilinearSample(const Volume& vol, const Q16Point& p);

// "maximum" quality's value at the same point: trilinear in double
// precision at P / 65536 exactly (all 16 fraction bits), not rounded.
double TrilinearExact(const Volume& vol, const Q16Point& p);

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_VIEW_H_
