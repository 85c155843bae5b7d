// SPDX-License-Identifier: MIT
// The software engine shaded and in the MIP modes (docs/DATAPATH.md
// "Shading") against the contract read literally: core's VoxelGradient and
// SampleGradient, DirectionIndex, MagnitudeIndex and ShadeEntry at every
// sample, the ray walked by Point / Inside (views) or voxel by voxel
// (axes), no skipping, no early stop. CTest runs this binary once per
// instruction set (VRC_SOFTWARE_ISA = scalar, avx2, avx512), so each of the
// engine's paths meets the same reference on the same random scenes (the
// seed is printed; VRC_SEED=<seed> replays it).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

// What a render shades with, and the tables the reference uses.
struct Scene {
  std::shared_ptr<const ShadeSetup> shade;  // null: unshaded
  RenderMode mode = RenderMode::kComposite;
};

// A smooth volume (so that gradients take every magnitude and direction),
// plateaus where the ramp clamps (zero gradients), and a little noise.
Volume SmoothVolume(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz,
                    int bits) {
  Volume v(nx, ny, nz, bits);
  const double max = v.max_value();
  std::uniform_real_distribution<double> u(-1, 1);
  const double cx = nx * (0.5 + 0.3 * u(rng)), cy = ny * (0.5 + 0.3 * u(rng));
  const double cz = nz * (0.5 + 0.3 * u(rng));
  const double r = std::max({nx, ny, nz}) * (0.3 + 0.1 * u(rng));
  const double slope = 2 + 6 * (u(rng) + 1);
  const int noise = 1 + static_cast<int>(rng() % 4);
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        const double d = std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) +
                                   (z - cz) * (z - cz));
        double f = 0.5 + (r - d) / (slope * r) * 2;
        f = std::min(1.0, std::max(0.0, f)) * max;
        int64_t q = static_cast<int64_t>(f) + static_cast<int64_t>(rng() % (2 * noise + 1)) - noise;
        if (f <= 0 || f >= max) q = static_cast<int64_t>(f);  // plateaus stay flat
        v.at(x, y, z) = static_cast<uint16_t>(std::min<int64_t>(std::max<int64_t>(q, 0), v.max_value()));
      }
    }
  }
  return v;
}

std::shared_ptr<const ShadeSetup> RandomShade(std::mt19937& rng, bool shade,
                                              bool go) {
  if (!shade && !go) return nullptr;
  auto s = std::make_shared<ShadeSetup>();
  s->shade = shade;
  std::uniform_real_distribution<double> u(0, 1);
  if (rng() % 2) {
    const double az = 360 * u(rng), el = 180 * u(rng) - 90;
    const double a = az * M_PI / 180, e = el * M_PI / 180;
    s->light = std::array<double, 3>{std::cos(e) * std::sin(a), std::sin(e),
                                     std::cos(e) * std::cos(a)};
  }
  s->material = Material{u(rng) * 0.5, u(rng), u(rng), 1 + 60 * u(rng)};
  s->two_sided = rng() % 2 == 0;
  s->spacing = {1, 1 + u(rng), 1};
  if (go) {
    s->gradient_opacity.resize(kMagEntries);
    for (uint8_t& f : s->gradient_opacity) f = static_cast<uint8_t>(rng() % 129);
  }
  return s;
}

// One sample's entry, shaded per the contract when the scene shades.
uint32_t Entry(const MapTable& map, uint16_t value, const Gradient& g,
               const ShadeTables* t, int voxel_bits, Rounding rd) {
  const uint32_t e = map.entry(value);
  if (!t) return e;
  const uint16_t rf = t->reflect[DirectionIndex(g)];
  return ShadeEntry(e, rf >> 8, rf & 0xff, t->fg[MagnitudeIndex(g, voxel_bits)], rd);
}

struct Ray {
  Accum a;
  bool had = false;
  uint32_t m = 0;
};

// Folds one sample into a reference ray.
void Fold(Ray& ray, const Scene& s, const MapTable& map, uint16_t value,
          const Gradient& g, const ShadeTables* t, int voxel_bits, Datapath dp) {
  if (s.mode == RenderMode::kComposite) {
    dp.Sample(ray.a, Entry(map, value, g, t, voxel_bits, dp.rounding));
    return;
  }
  const bool take = !ray.had || (s.mode == RenderMode::kMip ? value > ray.m : value < ray.m);
  if (take) ray.m = value;
  ray.had = true;
}

Accum Finish(const Ray& ray, const Scene& s, const MapTable& map, Datapath dp) {
  if (s.mode == RenderMode::kComposite) return ray.a;
  Accum a;
  if (ray.had) dp.Sample(a, map.entry(ray.m));
  return a;
}

RenderParams Params(const Scene& s, int bits, Rounding rd, bool skip) {
  RenderParams p;
  p.datapath = {bits, rd};
  p.skip = skip;
  p.mode = s.mode;
  p.shade = s.shade;
  p.threads = 2;
  return p;
}

std::unique_ptr<ShadeTables> Tables(const Scene& s, const RenderParams& p) {
  if (!s.shade || s.mode != RenderMode::kComposite) return nullptr;
  return std::make_unique<ShadeTables>(MakeShadeTables(*s.shade, ViewerDirection(p)));
}

// Along an axis, inside the box: each voxel a sample, its own gradient.
AccumImage AxisReference(const Volume& vol, const MapTable& map, const Scene& s,
                         const RenderParams& p) {
  const RayGeometry g(vol, p.dir, p.bbox.empty() ? BBox::Whole(vol) : p.bbox);
  const auto t = Tables(s, p);
  AccumImage out(g.width, g.height, p.datapath.bits);
  const int ka = p.dir.axis, ua = p.dir.u_axis(), va = p.dir.v_axis();
  for (uint32_t v = g.v0; v < g.v1; ++v) {
    for (uint32_t u = g.u0; u < g.u1; ++u) {
      Ray ray;
      for (uint32_t i = 0; i < g.samples_per_ray(); ++i) {
        uint32_t c[3];
        c[ua] = u;
        c[va] = v;
        c[ka] = p.dir.negative ? g.k1 - 1 - i : g.k0 + i;
        Fold(ray, s, map, vol.at(c[0], c[1], c[2]), VoxelGradient(vol, c[0], c[1], c[2]),
             t.get(), vol.bits(), p.datapath);
      }
      out.set(u, v, Finish(ray, s, map, p.datapath));
    }
  }
  return out;
}

// At a view: every k, Inside() decides, TrilinearSample and SampleGradient.
AccumImage ViewReference(const Volume& vol, const MapTable& map, const Scene& s,
                         const RenderParams& p) {
  const ViewGeometry geo(vol, *p.view, BBox::Whole(vol));
  const auto t = Tables(s, p);
  AccumImage out(geo.width(), geo.height(), p.datapath.bits);
  for (uint32_t j = 0; j < geo.height(); ++j) {
    for (uint32_t i = 0; i < geo.width(); ++i) {
      Ray ray;
      for (int64_t k = geo.k_lo(); k <= geo.k_hi(); ++k) {
        const Q16Point q = geo.Point(i, j, k);
        if (!geo.Inside(q)) continue;
        const Gradient gr = t ? SampleGradient(vol, q[0], q[1], q[2]) : Gradient{};
        Fold(ray, s, map, TrilinearSample(vol, q), gr, t.get(), vol.bits(), p.datapath);
      }
      out.set(i, j, Finish(ray, s, map, p.datapath));
    }
  }
  return out;
}

std::string What(const Scene& s, const RenderParams& p, int voxel_bits) {
  std::string w = std::string(SoftwareIsaName()) + " mode " + RenderModeName(s.mode) +
                  " bits " + std::to_string(p.datapath.bits) + " " +
                  RoundingName(p.datapath.rounding) + " skip " + std::to_string(p.skip) +
                  " r " + std::to_string(voxel_bits);
  if (s.shade) {
    w += std::string(" shade ") + (s.shade->shade ? "on" : "off") +
         (s.shade->two_sided ? " two-sided" : " one-sided") + " gradient-opacity " +
         (s.shade->gradient_opacity.empty() ? "off" : "on");
  }
  return w;
}

// The scenes every test walks: unshaded (the identity through the stage),
// shaded one- and two-sided, gradient opacity alone and with shading, MIP
// and MinIP.
std::vector<Scene> Scenes(std::mt19937& rng) {
  std::vector<Scene> out;
  for (const auto& [shade, go] : std::vector<std::pair<bool, bool>>{
           {true, false}, {true, false}, {false, true}, {true, true}}) {
    out.push_back(Scene{RandomShade(rng, shade, go), RenderMode::kComposite});
  }
  out.push_back(Scene{nullptr, RenderMode::kMip});
  out.push_back(Scene{nullptr, RenderMode::kMinip});
  return out;
}

void ExpectSame(const AccumImage& got, const AccumImage& want, const std::string& what) {
  ASSERT_EQ(got.width, want.width) << what;
  ASSERT_EQ(got.height, want.height) << what;
  uint64_t wrong = 0;
  for (uint32_t v = 0; v < want.height; ++v) {
    for (uint32_t u = 0; u < want.width; ++u) {
      if (got.at(u, v) != want.at(u, v) && wrong++ == 0) {
        const Accum g = got.at(u, v), w = want.at(u, v);
        ADD_FAILURE() << what << " pixel (" << u << "," << v << "): got A " << g.a << " C "
                      << g.r << "," << g.g << "," << g.b << ", want A " << w.a << " C " << w.r
                      << "," << w.g << "," << w.b;
      }
    }
  }
  EXPECT_EQ(wrong, 0u) << what;
}

TEST(ShadeSimd, AxesMatchTheContractEveryIsa) {
  std::mt19937 rng(test::Seed());
  std::printf("software engine ISA: %s\n", SoftwareIsaName());
  const auto engine = MakeSoftwareRenderer();
  for (int voxel_bits : {8, 12, 16}) {
    // Ragged against the 8- and 16-lane groups on every axis.
    const Volume vol = SmoothVolume(rng, 37, 29, 21, voxel_bits);
    const MapTable map = test::RandomMap(rng, voxel_bits);
    const std::vector<Scene> scenes = Scenes(rng);
    for (const Direction& d : AllDirections()) {
      for (const Scene& s : scenes) {
        for (int bits : {8, 12, 16}) {
          for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
            for (bool skip : {false, true}) {
              RenderParams p = Params(s, bits, rd, skip);
              p.dir = d;
              // Every second render in a box off the volume's faces.
              if ((bits + skip) % 2) p.bbox = BBox{{3, 2, 1}, {34, 26, 19}};
              const std::string what = What(s, p, voxel_bits) + " dir " + d.Name() +
                                       (p.bbox.empty() ? "" : " box");
              ExpectSame(engine->Render(vol, map, p).accum, AxisReference(vol, map, s, p), what);
            }
          }
        }
      }
    }
  }
}

TEST(ShadeSimd, ViewsMatchTheContractEveryIsa) {
  std::mt19937 rng(test::Seed());
  const auto engine = MakeSoftwareRenderer();
  const std::vector<std::pair<double, double>> angles = {
      {30, 20}, {-115, 40}, {0, 0}, {200, -35}};
  for (int voxel_bits : {8, 12, 16}) {
    const Volume vol = SmoothVolume(rng, 27, 22, 18, voxel_bits);
    const MapTable map = test::RandomMap(rng, voxel_bits);
    const std::vector<Scene> scenes = Scenes(rng);
    for (const auto& [az, el] : angles) {
      for (const Scene& s : scenes) {
        for (int bits : {8, 12, 16}) {
          for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
            for (bool skip : {false, true}) {
              RenderParams p = Params(s, bits, rd, skip);
              p.view = BasisFromAngles(az, el);
              const std::string what = What(s, p, voxel_bits) + " view " +
                                       std::to_string(az) + "," + std::to_string(el);
              ExpectSame(engine->Render(vol, map, p).accum, ViewReference(vol, map, s, p), what);
            }
          }
        }
      }
    }
  }
}

// 16-bit noise: gradients up to 2^16 - 1 a component, |G|^2 up to 35
// bits and L = |Gx| + |Gy| + |Gz| above 2^17, where a float quotient of
// the direction index rounds up to the next integer and needs its
// correction.
TEST(ShadeSimd, LargestGradientsMatchTheContractEveryIsa) {
  std::mt19937 rng(test::Seed());
  const auto engine = MakeSoftwareRenderer();
  Volume vol = test::RandomVolume(rng, 35, 26, 20, 16);
  for (uint64_t i = 0; i < vol.size(); ++i) {
    if (rng() % 2) vol.data()[i] = rng() % 2 ? 0 : 65535;
  }
  const MapTable map = test::RandomMap(rng, 16);
  for (int rep = 0; rep < 3; ++rep) {
    const Scene s{RandomShade(rng, true, rep > 0), RenderMode::kComposite};
    for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
      RenderParams p = Params(s, 16, rd, false);
      p.dir = AllDirections()[rng() % 6];
      ExpectSame(engine->Render(vol, map, p).accum, AxisReference(vol, map, s, p),
                 What(s, p, 16) + " dir " + p.dir.Name());
      p.view = BasisFromAngles(40 + rep * 70, 25 - rep * 20);
      ExpectSame(engine->Render(vol, map, p).accum, ViewReference(vol, map, s, p),
                 What(s, p, 16) + " view");
    }
  }
}

// Volumes of one to three voxels on an axis: the clamped neighbours, the
// last voxel's pair, groups wider than the face and the scalar rays for a
// volume one voxel wide along x; and 16 and 32 along x, whose last group of
// 8 or 16 lanes ends at the + face (a contiguous group's face lanes read
// their own voxel, not the next row's).
TEST(ShadeSimd, TinyVolumesMatchTheContractEveryIsa) {
  std::mt19937 rng(test::Seed());
  const auto engine = MakeSoftwareRenderer();
  const std::vector<std::array<uint32_t, 3>> sizes = {
      {2, 1, 3}, {1, 5, 4}, {3, 2, 1}, {2, 2, 2}, {17, 1, 2}, {3, 19, 2},
      {16, 3, 2}, {32, 2, 3}};
  for (const auto& n : sizes) {
    const Volume vol = test::RandomVolume(rng, n[0], n[1], n[2], 12);
    const MapTable map = test::RandomMap(rng, 12);
    for (const Scene& s : Scenes(rng)) {
      for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
        RenderParams p = Params(s, 12, rd, rng() % 2 == 0);
        const std::string size = " size " + std::to_string(n[0]) + "x" +
                                 std::to_string(n[1]) + "x" + std::to_string(n[2]);
        for (const Direction& d : AllDirections()) {
          p.dir = d;
          ExpectSame(engine->Render(vol, map, p).accum, AxisReference(vol, map, s, p),
                     What(s, p, 12) + size + " dir " + d.Name());
        }
        p.view = BasisFromAngles(35, 25);
        ExpectSame(engine->Render(vol, map, p).accum, ViewReference(vol, map, s, p),
                   What(s, p, 12) + size + " view 35,25");
      }
    }
  }
}

// Shading changes the picture (else the comparisons above would hold for an
// engine that ignored it): a lit sphere is not its unshaded render, and the
// MIP of a ramp is its largest value's entry.
TEST(ShadeSimd, ShadingAndMipChangeThePicture) {
  std::mt19937 rng(test::Seed());
  const Volume vol = SmoothVolume(rng, 33, 30, 25, 12);
  MapTable map(12);
  for (uint32_t i = 0; i < map.size(); ++i) map.set_entry(i, PackEntry(200, 150, 100, i > 300 ? 40 : 0));
  const auto engine = MakeSoftwareRenderer();
  RenderParams plain = Params(Scene{}, 12, Rounding::kTrunc, true);
  RenderParams lit = plain;
  auto s = std::make_shared<ShadeSetup>();
  s->shade = true;
  lit.shade = s;
  for (bool view : {false, true}) {
    if (view) plain.view = lit.view = BasisFromAngles(25, 15);
    EXPECT_NE(engine->Render(vol, map, plain).accum.data, engine->Render(vol, map, lit).accum.data)
        << SoftwareIsaName() << " view " << view;
  }
  RenderParams mip = Params(Scene{nullptr, RenderMode::kMip}, 12, Rounding::kTrunc, true);
  mip.dir = Direction{2, false};
  const AccumImage m = engine->Render(vol, map, mip).accum;
  uint32_t hi = 0;
  for (uint32_t z = 0; z < vol.dim(2); ++z) hi = std::max<uint32_t>(hi, vol.at(16, 15, z));
  Accum want;
  Datapath{12, Rounding::kTrunc}.Sample(want, map.entry(hi));
  EXPECT_EQ(m.at(16, 15), want) << SoftwareIsaName() << " max " << hi;
}

}  // namespace
}  // namespace vrc::host

namespace vrc::host {
namespace {

// A ball in empty space, so that whole blocks are skippable and, at a
// view, the skipping's look-ups decide which samples are composited: the
// shaded render with skipping is the brute-force one on every instruction
// set, whether or not the engine finds that looking blocks up pays. (Caught a
// shaded step that read the blocks without their strides.)
TEST(ShadeSimd, ABallInEmptySpaceSkipsExactlyShaded) {
  const uint32_t n = 48;
  Volume vol(n, n, n, 16);
  for (uint32_t z = 0; z < n; ++z)
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x) {
        const double dx = x - 23.5, dy = y - 23.5, dz = z - 23.5;
        vol.at(x, y, z) = std::sqrt(dx * dx + dy * dy + dz * dz) < 14 ? 60000 : 10000;
      }
  MapTable map(16);
  for (uint32_t v = 0; v < 65536; ++v) {
    map.set_entry(v, v < 20000 ? 0 : PackEntry(230, 200, 160, 8 + (v >> 12)));
  }
  const auto engine = MakeSoftwareRenderer();
  for (const auto& [az, el] : std::vector<std::pair<double, double>>{{30, 20}, {10, 5}}) {
    for (bool two_sided : {false, true}) {
      RenderParams p;
      p.view = BasisFromAngles(az, el);
      auto s = std::make_shared<ShadeSetup>();
      s->shade = true;
      s->two_sided = two_sided;
      p.shade = s;
      p.skip = false;
      const RenderResult brute = engine->Render(vol, map, p);
      p.skip = true;
      const RenderResult skipped = engine->Render(vol, map, p);
      ASSERT_EQ(skipped.accum.data.size(), brute.accum.data.size());
      EXPECT_TRUE(skipped.accum.data == brute.accum.data)
          << SoftwareIsaName() << " view " << az << "," << el << " two-sided " << two_sided;
    }
  }
}

}  // namespace
}  // namespace vrc::host

namespace vrc::host {
namespace {

// The voxels of `box` (empty: the volume) in the blocks of kBlockEdge^3
// (whole blocks from the origin) whose largest voxel is at least `cut`
// (MinIP: whose smallest is at most 4095 - cut): the samples a MIP of the
// picture along an axis reads when it leaves out the map's transparent
// bottom 0 .. cut - 1 (MinIP: top) and nothing else.
uint64_t KeptVoxels(const Volume& vol, BBox box, uint32_t cut, bool minip) {
  if (box.empty()) box = BBox::Whole(vol);
  const uint32_t bx = (vol.dim(0) + kBlockEdge - 1) / kBlockEdge;
  const uint32_t by = (vol.dim(1) + kBlockEdge - 1) / kBlockEdge;
  const uint32_t bz = (vol.dim(2) + kBlockEdge - 1) / kBlockEdge;
  std::vector<uint8_t> kept(uint64_t{bx} * by * bz, 0);
  auto block = [&](uint32_t x, uint32_t y, uint32_t z) {
    return x / kBlockEdge + bx * (y / kBlockEdge + uint64_t{by} * (z / kBlockEdge));
  };
  for (uint32_t z = 0; z < vol.dim(2); ++z)
    for (uint32_t y = 0; y < vol.dim(1); ++y)
      for (uint32_t x = 0; x < vol.dim(0); ++x) {
        const uint32_t s = vol.at(x, y, z);
        if (minip ? s <= 4095 - cut : s >= cut) kept[block(x, y, z)] = 1;
      }
  uint64_t n = 0;
  for (uint32_t z = box.lo[2]; z < box.hi[2]; ++z)
    for (uint32_t y = box.lo[1]; y < box.hi[1]; ++y)
      for (uint32_t x = box.lo[0]; x < box.hi[0]; ++x) n += kept[block(x, y, z)];
  return n;
}

// MIP and MinIP of the picture alone (want_values false) skip the blocks
// in the map's transparent range at the bottom (MinIP: top) of the table:
// small balls of random values in noisy empty space, a map transparent
// below a cut and again in a band above it, and a ball of values in the
// band inside a visible rim (the band must not be skipped: a ray whose
// maximum lies there ends cleared, one that skipped it would show the
// rim's value; skipping by the map itself fails here), random views: the accumulators are those with the
// values wanted (every inside sample read), and on the vector paths the
// empty space is left out.
TEST(ShadeSimd, MipOfThePictureSkipsTheTransparentBottomExactly) {
  std::mt19937 rng(test::Seed());
  const auto engine = MakeSoftwareRenderer();
  bool skipped_some = false, axis_skipped = false;
  for (int t = 0; t < 8; ++t) {
    const uint32_t n = 84 + rng() % 4;  // 79 and more on each axis
    Volume vol(n, n - 3, n - 5, 12);
    const bool minip = t % 2 == 1;
    const uint32_t cut = 200 + rng() % 800, b1 = cut + 1500 + rng() % 1000, b2 = b1 + 500;
    // Along one axis: noise below the cut, small balls of random values, a
    // visible layer (48 .. 55) below the band and the band to the far face
    // (56 ..). A ray through the band ends cleared (its maximum is in the
    // band); one that left out the band's blocks, as skipping by the map's
    // transparency would, keeps only the cells across the layer's face,
    // whose values mostly lie below the band.
    const int axis = t % 3;
    for (uint32_t z = 0; z < vol.dim(2); ++z)
      for (uint32_t y = 0; y < vol.dim(1); ++y)
        for (uint32_t x = 0; x < n; ++x) {
          const uint32_t w = axis == 0 ? x : axis == 1 ? y : z;
          vol.at(x, y, z) = static_cast<uint16_t>(w >= 56   ? b1 + rng() % 500
                                                  : w >= 48 ? cut + rng() % 50
                                                            : rng() % 200);
        }
    // Two balls low on every axis, and two in the noise at the corners of
    // the other two axes, far and near: across the layers they make a
    // ray's (or a row's) last or first block the only one it keeps.
    for (int b = 0; b < 4; ++b) {
      double c[3];
      for (int i = 0; i < 3; ++i) {
        const uint32_t edge = rng() % 3;
        c[i] = b < 2 || i == axis ? rng() % 40 : b == 2 ? vol.dim(i) - 1 - edge : edge;
      }
      const double cx = c[0], cy = c[1], cz = c[2], r = 3 + rng() % 5;
      for (uint32_t z = 0; z < vol.dim(2); ++z)
        for (uint32_t y = 0; y < vol.dim(1); ++y)
          for (uint32_t x = 0; x < n; ++x)
            if (std::hypot(x - cx, y - cy, z - cz) < r) {
              vol.at(x, y, z) = static_cast<uint16_t>(300 + rng() % 3796);
            }
    }
    MapTable map(12);
    for (uint32_t v = 0; v < map.size(); ++v) {
      const uint32_t x = minip ? 4095 - v : v;  // MinIP: the same at the top
      const bool clear = x < cut || (x >= b1 && x < b2);
      map.set_entry(v, clear ? 0 : PackEntry(rng() % 256, rng() % 256, rng() % 256, 1 + rng() % 127));
    }
    if (minip) {  // the empty space high, the band low
      for (uint32_t i = 0; i < vol.size(); ++i) vol.data()[i] = static_cast<uint16_t>(4095 - vol.data()[i]);
    }
    RenderParams p;
    p.datapath = {12, t % 4 < 2 ? Rounding::kTrunc : Rounding::kNearest};
    p.mode = minip ? RenderMode::kMinip : RenderMode::kMip;
    p.view = BasisFromAngles(static_cast<double>(rng() % 360), static_cast<double>(rng() % 120) - 60);
    const RenderResult all = engine->Render(vol, map, p);
    p.want_values = false;
    const RenderResult picture = engine->Render(vol, map, p);
    const std::string what = std::string(SoftwareIsaName()) + (minip ? " minip" : " mip") +
                             " cut " + std::to_string(cut) + " view " + p.view->ToString();
    ASSERT_EQ(picture.accum.data.size(), all.accum.data.size()) << what;
    EXPECT_TRUE(picture.accum.data == all.accum.data) << what;
    EXPECT_EQ(all.values.size(), all.accum.data.size() / 4) << what;
    skipped_some = skipped_some || picture.stats.samples_visited < all.stats.samples_visited;
    // Along each axis (the --dir rows, and a view along it), in a box every
    // second time: the blocks below the cut are left out, the band's kept.
    for (const Direction& d : AllDirections()) {
      RenderParams a = p;
      a.view.reset();
      a.dir = d;
      a.want_values = true;
      if ((t + static_cast<int>(d.axis)) % 2) a.bbox = BBox{{5, 3, 9}, {n - 4, n - 9, n - 7}};
      const RenderResult axis_all = engine->Render(vol, map, a);
      a.want_values = false;
      const RenderResult axis_picture = engine->Render(vol, map, a);
      const std::string at = what + " dir " + d.Name() + (a.bbox.empty() ? "" : " box");
      ASSERT_EQ(axis_picture.accum.data.size(), axis_all.accum.data.size()) << at;
      EXPECT_TRUE(axis_picture.accum.data == axis_all.accum.data) << at;
      EXPECT_LE(axis_picture.stats.samples_visited, axis_all.stats.samples_visited) << at;
      axis_skipped = axis_skipped ||
                     axis_picture.stats.samples_visited < axis_all.stats.samples_visited;
      // Against brute force (skipping off, every sample read) and the
      // contract read literally, integer for integer.
      a.skip = false;
      const RenderResult axis_brute = engine->Render(vol, map, a);
      a.skip = true;
      EXPECT_EQ(axis_brute.stats.samples_visited, axis_brute.stats.samples_total) << at;
      ExpectSame(axis_picture.accum, axis_brute.accum, at + " against brute force");
      ExpectSame(axis_picture.accum, AxisReference(vol, map, Scene{nullptr, a.mode}, a),
                 at + " against the contract");
      // Every path leaves out the transparent bottom's blocks: the vector
      // rows read exactly the box's voxels in the other blocks; the scalar
      // rays at most those (they skip by value and stop at 2^r - 1 too).
      const uint64_t kept = KeptVoxels(vol, a.bbox, cut, minip);
      const uint64_t visited = axis_picture.stats.samples_visited;
      if (std::string(SoftwareIsaName()) == "scalar") {
        EXPECT_LE(visited, kept) << at;
      } else {
        EXPECT_EQ(visited, kept) << at;
      }
      // Far below the total: the blocks below the layer (48 of 79 and more
      // voxels on the axis) are empty but where the small balls lie.
      EXPECT_LT(visited, axis_picture.stats.samples_total * 6 / 10)
          << at << ": read " << visited << " of " << axis_picture.stats.samples_total;
      if (d.axis == 2 && !d.negative) {  // a view along z (the axis path)
        a.dir = Direction{};
        a.view = BasisFromAngles(0, 0);
        const RenderResult view_picture = engine->Render(vol, map, a);
        a.want_values = true;
        ExpectSame(view_picture.accum, engine->Render(vol, map, a).accum, at + " as a view");
      }
    }
  }
  if (std::string(SoftwareIsaName()) != "scalar") {
    EXPECT_TRUE(skipped_some);
  }
  // ModeRowSkip16 (software_avx512.cc), ModeRowSkip (software_avx2.cc),
  // MipAxisRow (software_shaded.cc).
  EXPECT_TRUE(axis_skipped);
}

}  // namespace
}  // namespace vrc::host

namespace vrc::host {
namespace {

// VRC_VIEW_LOOKUPS for one scope (always, never: the any-view paths look
// the blocks up on every ray, or only cut the rays' ends; empty: as the
// engine judges), restored after.
class ScopedLookups {
 public:
  explicit ScopedLookups(const std::string& value) {
    if (const char* old = std::getenv("VRC_VIEW_LOOKUPS")) old_ = old, had_ = true;
    if (value.empty()) {
      unsetenv("VRC_VIEW_LOOKUPS");
    } else {
      setenv("VRC_VIEW_LOOKUPS", value.c_str(), 1);
    }
  }
  ~ScopedLookups() {
    if (had_) {
      setenv("VRC_VIEW_LOOKUPS", old_.c_str(), 1);
    } else {
      unsetenv("VRC_VIEW_LOOKUPS");
    }
  }

 private:
  std::string old_;
  bool had_ = false;
};

// Air below `cut` (noise), a few small balls of values above it, and
// specks above it on the last voxel of blocks on all three axes (x, y, z =
// 7 mod 8). A sample reads its floor corner's block and the + neighbours,
// so a speck there is read by the samples at the very faces of the region
// the skipping keeps around it: a ray's first or last kept sample is then
// often its maximum (or, shaded, its only visible sample), and a stream that
// cut one kept sample too many would change the picture.
Volume SpeckVolume(std::mt19937& rng, const std::array<uint32_t, 3>& n, int bits,
                   uint32_t cut) {
  Volume vol(n[0], n[1], n[2], bits);
  const uint32_t top = vol.max_value();
  for (uint64_t i = 0; i < vol.size(); ++i) vol.data()[i] = static_cast<uint16_t>(rng() % cut);
  const auto bright = [&] { return static_cast<uint16_t>(cut + 1 + rng() % (top - cut)); };
  for (int b = 0; b < 3; ++b) {
    const double cx = rng() % n[0], cy = rng() % n[1], cz = rng() % n[2], r = 2 + rng() % 3;
    for (uint32_t z = 0; z < n[2]; ++z)
      for (uint32_t y = 0; y < n[1]; ++y)
        for (uint32_t x = 0; x < n[0]; ++x)
          if (std::hypot(x - cx, y - cy, z - cz) < r) vol.at(x, y, z) = bright();
  }
  for (int s = 0; s < 10; ++s) {
    uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = s % 2 ? rng() % n[a] : std::min(n[a] - 1, 8 * static_cast<uint32_t>(rng() % (n[a] / 8 + 1)) + 7);
    }
    vol.at(c[0], c[1], c[2]) = bright();
  }
  return vol;
}

// A MIP / MinIP ray's extreme value per pixel, read literally (every k,
// Inside, TrilinearSample), -1 where the ray has no inside sample.
std::vector<int32_t> ModeReference(const Volume& vol, const ViewBasis& view, bool max) {
  const ViewGeometry geo(vol, view, BBox::Whole(vol));
  std::vector<int32_t> m(uint64_t{geo.width()} * geo.height(), -1);
  for (uint32_t j = 0; j < geo.height(); ++j) {
    for (uint32_t i = 0; i < geo.width(); ++i) {
      int32_t& best = m[uint64_t{j} * geo.width() + i];
      for (int64_t k = geo.k_lo(); k <= geo.k_hi(); ++k) {
        const Q16Point q = geo.Point(i, j, k);
        if (!geo.Inside(q)) continue;
        const int32_t s = TrilinearSample(vol, q);
        if (best < 0 || (max ? s > best : s < best)) best = s;
      }
    }
  }
  return m;
}

// The AVX-512 stream's cut (each ray from its first to its last sample the
// skipping keeps, by blocks and by the finer clear cells) and leaps, shaded
// and in the MIP modes, against the contract read literally, on random
// speck volumes at random views (printed), B 8, 12 and 16, skipping on and
// off, the values wanted or not, the blocks looked up always, never or as
// the engine judges. Every ISA meets the same reference (the AVX2 lanes
// and the scalar rays too).
TEST(ShadeSimd, StreamsCutRaysToTheirKeptSamplesExactly) {
  std::mt19937 rng(test::Seed());
  const auto engine = MakeSoftwareRenderer();
  uint64_t read_picture = 0, read_values = 0;
  for (int t = 0; t < 6; ++t) {
    const int voxel_bits = t % 3 == 0 ? 8 : t % 3 == 1 ? 12 : 16;
    const std::array<uint32_t, 3> n = {40 + static_cast<uint32_t>(rng() % 24),
                                       33 + static_cast<uint32_t>(rng() % 24),
                                       30 + static_cast<uint32_t>(rng() % 24)};
    const uint32_t top = (1u << voxel_bits) - 1;
    const uint32_t cut = top / 16 + static_cast<uint32_t>(rng() % (top / 16));
    const Volume base = SpeckVolume(rng, n, voxel_bits, cut);
    // Transparent below the cut and in a band above it (MinIP: the same
    // from the top: volume and map flipped).
    const uint32_t b1 = cut + (top - cut) / 3, b2 = b1 + (top - cut) / 8;
    MapTable base_map(voxel_bits);
    for (uint32_t v = 0; v <= top; ++v) {
      const bool clear = v < cut || (v >= b1 && v < b2);
      base_map.set_entry(v, clear ? 0 : PackEntry(rng() % 256, rng() % 256, rng() % 256,
                                                  1 + rng() % 127));
    }
    for (RenderMode mode : {RenderMode::kMip, RenderMode::kMinip, RenderMode::kComposite}) {
      const bool flip = mode == RenderMode::kMinip;
      Volume vol = base;
      MapTable map(voxel_bits);
      for (uint32_t v = 0; v <= top; ++v) map.set_entry(v, base_map.entry(flip ? top - v : v));
      if (flip) {
        for (uint64_t i = 0; i < vol.size(); ++i) vol.data()[i] = static_cast<uint16_t>(top - vol.data()[i]);
      }
      const Scene s{mode == RenderMode::kComposite ? RandomShade(rng, true, rng() % 2 == 0)
                                                   : nullptr,
                    mode};
      const double az = rng() % 3600 / 10.0, el = static_cast<double>(rng() % 1600) / 10.0 - 80;
      const ViewBasis view = BasisFromAngles(az, el);
      std::vector<int32_t> m;
      if (mode != RenderMode::kComposite) m = ModeReference(vol, view, mode == RenderMode::kMip);
      for (int bits : {8, 12, 16}) {
        const Rounding rd = rng() % 2 ? Rounding::kTrunc : Rounding::kNearest;
        AccumImage want;
        RenderParams p = Params(s, bits, rd, false);
        p.view = view;
        if (mode == RenderMode::kComposite) {
          want = ViewReference(vol, map, s, p);
        } else {
          const ViewGeometry geo(vol, view, BBox::Whole(vol));
          want = AccumImage(geo.width(), geo.height(), bits);
          for (uint32_t j = 0; j < geo.height(); ++j) {
            for (uint32_t i = 0; i < geo.width(); ++i) {
              const int32_t best = m[uint64_t{j} * geo.width() + i];
              Accum a;
              if (best >= 0) p.datapath.Sample(a, map.entry(static_cast<uint16_t>(best)));
              want.set(i, j, a);
            }
          }
        }
        for (bool skip : {false, true}) {
          for (bool values : {true, false}) {
            if (!values && mode == RenderMode::kComposite) continue;
            for (const std::string lookups : {"", "always", "never"}) {
              if (!skip && !lookups.empty()) continue;
              const ScopedLookups scope(lookups);
              p.skip = skip;
              p.want_values = values;
              const RenderResult got = engine->Render(vol, map, p);
              const std::string what = What(s, p, voxel_bits) + " size " + std::to_string(n[0]) +
                                       "x" + std::to_string(n[1]) + "x" + std::to_string(n[2]) +
                                       " cut " + std::to_string(cut) + " view " +
                                       std::to_string(az) + "," + std::to_string(el) +
                                       " values " + std::to_string(values) + " lookups '" +
                                       lookups + "'";
              ExpectSame(got.accum, want, what);
              if (mode == RenderMode::kComposite) continue;
              if (values) {
                ASSERT_EQ(got.values.size(), m.size()) << what;
                uint64_t wrong = 0;
                for (size_t i = 0; i < m.size(); ++i) {
                  if (got.values[i] != std::max(m[i], 0) && wrong++ == 0) {
                    ADD_FAILURE() << what << " value " << i << ": got " << got.values[i]
                                  << ", want " << std::max(m[i], 0);
                  }
                }
                EXPECT_EQ(wrong, 0u) << what;
              }
              if (skip) (values ? read_values : read_picture) += got.stats.samples_visited;
            }
          }
        }
      }
    }
  }
  // The picture alone leaves the air out on the vector paths.
  if (std::string(SoftwareIsaName()) != "scalar") {
    EXPECT_LT(read_picture * 4, read_values * 3) << read_picture << " of " << read_values;
  }
}

}  // namespace
}  // namespace vrc::host
