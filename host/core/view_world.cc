// SPDX-License-Identifier: MIT
#include "host/core/view_world.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "host/core/error.h"
#include "host/core/strings.h"
#include "host/core/volume.h"

namespace vrc::host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxSpacingRatio = 64;

// x * 65536 to the nearest integer, ties away from zero (std::round).
int32_t Q(double x) { return static_cast<int32_t>(std::round(x * 65536.0)); }

Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
          a[0] * b[1] - a[1] * b[0]};
}

double Dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }

std::string SpacingText(const std::array<float, 3>& s) {
  return Num(s[0], 6) + "," + Num(s[1], 6) + "," + Num(s[2], 6);
}

bool ParseNumber(const std::string& s, double* out) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

WorldFrame FrameFromAngles(double az, double el, const Vec3& up,
                           const std::string& option) {
  if (!std::isfinite(az) || !std::isfinite(el)) {
    throw UsageError(option + ": angles must be finite numbers");
  }
  const double n = Norm(up);
  if (!(n > 0) || !std::isfinite(n)) {
    throw UsageError(option + ": the up vector has no length");
  }
  const Vec3 w = {up[0] / n, up[1] / n, up[2] / n};
  const Vec3 g = std::fabs(w[2]) > std::max(std::fabs(w[0]), std::fabs(w[1]))
                     ? Vec3{0, -1, 0}
                     : Vec3{0, 0, 1};
  const double gw = Dot(g, w);
  Vec3 f0 = {g[0] - gw * w[0], g[1] - gw * w[1], g[2] - gw * w[2]};
  const double fn = Norm(f0);
  for (double& c : f0) c /= fn;
  const Vec3 r0 = Cross(f0, w);
  const double a = az * kPi / 180.0, e = el * kPi / 180.0;
  const double ca = std::cos(a), sa = std::sin(a), ce = std::cos(e), se = std::sin(e);
  WorldFrame fr;
  for (int i = 0; i < 3; ++i) {
    const double f = ca * f0[i] + sa * r0[i];
    fr.u[i] = ca * r0[i] - sa * f0[i];
    fr.v[i] = se * f - ce * w[i];
    fr.d[i] = ce * f + se * w[i];
  }
  return fr;
}

void CheckStep(double step, const std::string& option) {
  if (!(std::isfinite(step) && step >= kMinStep && step <= 1)) {
    throw UsageError(option + " " + Num(step, 6) + ": must be a number from " +
                     Num(kMinStep, 6) + " to 1 (a sample every that many voxels)");
  }
}

MapTable StepOpacityMap(const MapTable& map, double step) {
  if (step == 1) return map;
  MapTable out = map;
  for (uint32_t v = 0; v < map.size(); ++v) {
    const uint32_t e = map.entry(v);
    const double a = static_cast<double>(e >> 24);
    const auto s = static_cast<uint32_t>(
        std::floor(128 * (1 - std::pow(1 - a / 128, step)) + 0.5));
    out.set_entry(v, (e & 0xffffffu) | s << 24);
  }
  return out;
}

ViewBasis VoxelBasis(const WorldFrame& f, const std::array<float, 3>& spacing,
                     bool aspect, const std::string& option, double step) {
  CheckStep(step, "--step");
  ViewBasis b;
  for (float s : spacing) {
    if (!(std::isfinite(s) && s > 0)) {
      throw UsageError(option + ": spacing " + SpacingText(spacing) +
                  ": each must be a finite number above 0");
    }
  }
  const double h = std::min({double{spacing[0]}, double{spacing[1]}, double{spacing[2]}});
  const double big = std::max({double{spacing[0]}, double{spacing[1]}, double{spacing[2]}});
  if (!aspect || h == big) {
    for (int a = 0; a < 3; ++a) {
      b.u[a] = Q(f.u[a]);
      b.v[a] = Q(f.v[a]);
      b.d[a] = Q(step * f.d[a]);
    }
    // A finer step: the extents of a step of one voxel (§2, "A finer step").
    if (step != 1) {
      b.world = true;
      for (int a = 0; a < 3; ++a) {
        b.eu[a] = b.u[a];
        b.ev[a] = b.v[a];
        b.ed[a] = Q(f.d[a] / step);
      }
    }
    CheckBasis(b, option);
    return b;
  }
  if (big / h > kMaxSpacingRatio) {
    throw UsageError(option + ": spacing " + SpacingText(spacing) +
                ": the ratio " + Num(big / h, 6) +
                " is above 64; turn the aspect off (--no-aspect)");
  }
  double t[3], m2 = 0;
  for (int a = 0; a < 3; ++a) {
    t[a] = h / spacing[a];
    m2 += (t[a] * f.d[a]) * (t[a] * f.d[a]);
  }
  const double m = std::sqrt(m2);
  b.world = true;
  for (int a = 0; a < 3; ++a) {
    b.u[a] = Q(t[a] * f.u[a]);
    b.v[a] = Q(t[a] * f.v[a]);
    b.d[a] = Q(step * t[a] * f.d[a] / m);
    b.eu[a] = Q(f.u[a] / t[a]);
    b.ev[a] = Q(f.v[a] / t[a]);
    b.ed[a] = Q(m * f.d[a] / (step * t[a]));
  }
  CheckBasis(b, option);
  return b;
}

Vec3 DefaultUp(const Volume& v) {
  if (!v.orientation.known) return {0, -1, 0};
  // The superior (third world) component of each voxel axis's direction.
  return {v.orientation.axis[0][2], v.orientation.axis[1][2], v.orientation.axis[2][2]};
}

Vec3 ParseUp(const std::string& s, const std::string& option) {
  if (s.size() == 2 && (s[0] == '+' || s[0] == '-')) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(s[1])));
    if (c >= 'x' && c <= 'z') {
      Vec3 v{0, 0, 0};
      v[c - 'x'] = s[0] == '+' ? 1 : -1;
      return v;
    }
  }
  const auto f = SplitCommas(s);
  Vec3 v{};
  if (f.size() != 3 || !ParseNumber(f[0], &v[0]) || !ParseNumber(f[1], &v[1]) ||
      !ParseNumber(f[2], &v[2])) {
    throw UsageError(option + " '" + s + "': expected +x -x +y -y +z -z or X,Y,Z (three finite numbers)");
  }
  const double n = Norm(v);
  if (!(n > 0) || !std::isfinite(n)) {
    throw UsageError(option + " '" + s + "': the up vector has no length");
  }
  return v;
}

WorldFrame InVoxelAxes(const WorldFrame& ras, const Orientation& o) {
  WorldFrame f;
  for (int a = 0; a < 3; ++a) {
    f.u[a] = Dot(o.axis[a], ras.u);
    f.v[a] = Dot(o.axis[a], ras.v);
    f.d[a] = Dot(o.axis[a], ras.d);
  }
  return f;
}

bool AnglesOfFrame(const WorldFrame& in, double* az, Vec3* up) {
  Vec3 d = in.d, u = in.u;
  const double nd = Norm(d);
  if (!(nd > 0) || !std::isfinite(nd)) return false;
  for (double& c : d) c /= nd;
  const double ud = Dot(u, d);
  for (int a = 0; a < 3; ++a) u[a] -= ud * d[a];
  const double nu = Norm(u);
  if (!(nu > 1e-9) || !std::isfinite(nu)) return false;
  for (double& c : u) c /= nu;
  const Vec3 v = Cross(d, u);
  if (!(Dot(v, in.v) > 0)) return false;  // left-handed (a mirror) or no v
  *up = {-v[0], -v[1], -v[2]};
  // f0 and r0 of that up (FrameFromAngles), then d = cos az f0 + sin az r0.
  const WorldFrame zero = FrameFromAngles(0, 0, *up);
  *az = std::atan2(Dot(d, zero.u), Dot(d, zero.d)) * 180.0 / kPi;
  return true;
}

bool NamedViewAngles(const std::string& name, double* az, double* el) {
  struct Named {
    const char* name;
    double az, el;
  };
  static const Named kViews[] = {{"anterior", 0, 0},     {"posterior", 180, 0},
                                 {"right", 90, 0},       {"left", -90, 0},
                                 {"superior", 180, -90}, {"inferior", 0, 90}};
  for (const Named& n : kViews) {
    if (name == n.name) {
      *az = n.az;
      *el = n.el;
      return true;
    }
  }
  return false;
}

ViewChoice ParseViewRequest(const std::string& view, const std::string& basis,
                             const std::string& up, bool dir_given,
                             const std::string& dir, bool anatomical) {
  ViewChoice r;
  if (!up.empty()) {
    r.up = ParseUp(up, "--up");
    r.up_text = up;
  }
  if (!view.empty() && !basis.empty()) {
    throw UsageError("--view '" + view + "': give --view or --basis, not both");
  }
  if (view.empty() && basis.empty()) return r;
  const std::string opt = view.empty() ? "--basis" : "--view";
  r.text = view.empty() ? basis : view;
  if (dir_given) {
    throw UsageError(opt + " '" + r.text + "': --dir " + dir +
                " is a view direction too; give one of them");
  }
  if (!basis.empty()) {
    if (r.up) {
      throw UsageError("--up '" + up + "': --basis is nine voxel-space integers; it takes no up");
    }
    r.kind = ViewChoice::Kind::kBasis;
    r.basis = ParseBasis(basis, "--basis");
    return r;
  }
  if (NamedViewAngles(view, &r.az, &r.el)) {
    if (!anatomical) {
      throw UsageError("--view '" + view +
                  "': a named view needs --anatomical (a volume turned to RAS)");
    }
    if (r.up) {
      throw UsageError("--up '" + up + "': the named view '" + view + "' has its own up");
    }
    r.kind = ViewChoice::Kind::kNamed;
    return r;
  }
  const auto f = SplitCommas(view);
  if (f.size() != 2 || !ParseNumber(f[0], &r.az) || !ParseNumber(f[1], &r.el)) {
    throw UsageError("--view '" + view +
                "': expected AZ,EL in degrees (two finite numbers) or a named view "
                "(anterior, posterior, left, right, superior, inferior)");
  }
  r.kind = ViewChoice::Kind::kAngles;
  return r;
}

void CheckStepRequest(const ViewChoice& r) {
  CheckStep(r.step, "--step");
  if (r.step != 1 && r.kind == ViewChoice::Kind::kNone) {
    throw UsageError("--step " + Num(r.step, 6) +
                     ": needs --view (a --dir render samples every voxel)");
  }
  if (r.step != 1 && r.kind == ViewChoice::Kind::kBasis) {
    throw UsageError("--step " + Num(r.step, 6) + ": not with --basis (its D is the step)");
  }
}

std::optional<ViewBasis> ResolveView(const ViewChoice& r, const Volume& vol,
                                     bool aspect) {
  CheckStepRequest(r);
  switch (r.kind) {
    case ViewChoice::Kind::kNone:
      return std::nullopt;
    case ViewChoice::Kind::kBasis:
      return r.basis;
    case ViewChoice::Kind::kNamed:
      if (!vol.orientation.known) {
        throw UsageError("--view '" + r.text +
                    "': the volume gives no orientation, so it has no anatomical views");
      }
      return VoxelBasis(InVoxelAxes(FrameFromAngles(r.az, r.el, {0, 0, 1}), vol.orientation),
                        vol.spacing, aspect, "--view", r.step);
    case ViewChoice::Kind::kAngles:
      break;
  }
  const Vec3 up = r.up ? *r.up : DefaultUp(vol);
  return VoxelBasis(FrameFromAngles(r.az, r.el, up), vol.spacing, aspect, "--view", r.step);
}

PictureTurn TurnForUp(Direction dir, const Vec3& up, const std::string& option) {
  const int ua = dir.u_axis(), va = dir.v_axis();
  const double n = Norm(up);
  const double pu = up[ua], pv = up[va];
  if (!(std::max(std::fabs(pu), std::fabs(pv)) > 1e-6 * n)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%g,%g,%g)", up[0], up[1], up[2]);
    throw UsageError(option + " " + buf + ": parallel to the view direction --dir " + dir.Name());
  }
  // Screen down: minus the image-plane axis nearest to up.
  Vec3 down{0, 0, 0};
  const int top_axis = std::fabs(pu) >= std::fabs(pv) ? ua : va;
  down[top_axis] = up[top_axis] > 0 ? -1 : 1;
  Vec3 d{0, 0, 0};
  d[dir.axis] = dir.negative ? -1 : 1;
  const Vec3 right = Cross(down, d);  // v x d = u
  PictureTurn t;
  t.transpose = top_axis == ua;
  // After a transpose the columns run along the v axis, the rows along u.
  const int col_axis = t.transpose ? va : ua, row_axis = t.transpose ? ua : va;
  t.flip_x = right[col_axis] < 0;
  t.flip_y = down[row_axis] < 0;
  return t;
}

PictureTurn DirPictureTurn(const Volume& vol, Direction dir,
                           const std::optional<Vec3>& up, const std::string& option) {
  if (up) return TurnForUp(dir, *up, option);
  if (!vol.orientation.known) return {};
  const auto& ax = vol.orientation.axis;
  Vec3 s = DefaultUp(vol);
  if (std::fabs(s[dir.axis]) >
      std::max(std::fabs(s[dir.u_axis()]), std::fabs(s[dir.v_axis()]))) {
    s = {ax[0][1], ax[1][1], ax[2][1]};  // anterior
  }
  return TurnForUp(dir, s, "--dir " + dir.Name() + ": the default up");
}

}  // namespace vrc::host
