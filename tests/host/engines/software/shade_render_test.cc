// SPDX-License-Identifier: MIT
// The software engines' shading, gradient opacity and MIP / MinIP
// (docs/DATAPATH.md "Shading"): the fixed-point engine against a brute-force
// walk of the contract built here from host/core/shade.h and the datapath
// alone (coordinates, SampleGradient from the voxels, no gradient volume,
// no skipping), along the six axes and at angles, B = 8, 12, 16, both
// roundings, skipping on and off; a sphere lit from +x; "maximum" shaded
// and MIP beside the fixed point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "host/io/generate.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

// A volume with structure: random values in blobs, a low constant between
// them (so that skipping by opacity and by value both find whole blocks).
Volume BlobVolume(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz, int bits) {
  Volume v(nx, ny, nz, bits);
  const uint32_t max = v.max_value();
  double c[3][3];
  for (auto& b : c) {
    b[0] = rng() % nx;
    b[1] = rng() % ny;
    b[2] = rng() % nz;
  }
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        bool in = false;
        for (auto& b : c) {
          const double dx = x - b[0], dy = y - b[1], dz = z - b[2];
          in = in || dx * dx + dy * dy + dz * dz < 30;
        }
        v.at(x, y, z) = static_cast<uint16_t>(in ? rng() % (max + 1) : max / 16);
      }
    }
  }
  return v;
}

// A map transparent up to a sixth of the range, random above.
MapTable BlobMap(std::mt19937& rng, int bits) {
  MapTable m = test::RandomMap(rng, bits);
  for (uint32_t i = 0; i <= m.size() / 6; ++i) m.set_entry(i, m.entry(i) & 0x00ffffffu);
  return m;
}

std::shared_ptr<ShadeSetup> RandomSetup(std::mt19937& rng, int n) {
  auto s = std::make_shared<ShadeSetup>();
  s->shade = n % 3 != 2;  // shading, gradient opacity, or both
  if (n % 3 != 0) {
    s->gradient_opacity.resize(kMagEntries);
    for (auto& f : s->gradient_opacity) f = static_cast<uint8_t>(rng() % 129);
  }
  s->two_sided = rng() % 2 == 0;
  if (rng() % 2) {
    const double az = (rng() % 360) * M_PI / 180, el = (rng() % 160 - 80) * M_PI / 180;
    s->light = std::array<double, 3>{-std::sin(az) * std::cos(el), std::sin(el),
                                     -std::cos(az) * std::cos(el)};
  }
  s->material = Material{0.1 + (rng() % 5) * 0.05, 0.6, 0.2 + (rng() % 3) * 0.1,
                         static_cast<double>(1 + rng() % 40)};
  return s;
}

// The reference's shading stage: the tables core builds, read per sample.
struct RefShade {
  ShadeTables t;
  int bits;
  Rounding r;
  uint32_t Entry(uint32_t e, const Gradient& g) const {
    const uint16_t w = t.reflect[DirectionIndex(g)];
    return ShadeEntry(e, w >> 8, w & 0xff, t.fg[MagnitudeIndex(g, bits)], r);
  }
};

// Composite (shaded) or MIP along an axis, brute force, by coordinates.
AccumImage RefAxis(const Volume& v, const MapTable& m, Direction d, const BBox& b,
                   const Datapath& dp, RenderMode mode, const RefShade* sh,
                   std::vector<uint16_t>* values) {
  const int ua = d.u_axis(), va = d.v_axis(), ka = d.axis;
  AccumImage img(v.dim(ua), v.dim(va), dp.bits);
  values->assign(uint64_t{img.width} * img.height, 0);
  for (uint32_t pv = b.lo[va]; pv < b.hi[va]; ++pv) {
    for (uint32_t pu = b.lo[ua]; pu < b.hi[ua]; ++pu) {
      Accum a;
      int64_t mv = -1;
      for (uint32_t i = 0; i < b.hi[ka] - b.lo[ka]; ++i) {
        uint32_t c[3];
        c[ua] = pu;
        c[va] = pv;
        c[ka] = d.negative ? b.hi[ka] - 1 - i : b.lo[ka] + i;
        const uint16_t s = v.at(c[0], c[1], c[2]);
        if (mode == RenderMode::kComposite) {
          dp.Sample(a, sh->Entry(m.entry(s), VoxelGradient(v, c[0], c[1], c[2])));
        } else if (mv < 0 || (mode == RenderMode::kMip ? s > mv : s < mv)) {
          mv = s;
        }
      }
      if (mv >= 0) {
        dp.Sample(a, m.entry(static_cast<uint32_t>(mv)));
        (*values)[uint64_t{pv} * img.width + pu] = static_cast<uint16_t>(mv);
      }
      img.set(pu, pv, a);
    }
  }
  return img;
}

// The same at an angle: every k, Inside(), TrilinearSample and SampleGradient.
AccumImage RefView(const Volume& v, const MapTable& m, const ViewBasis& basis,
                   const BBox& box, const Datapath& dp, RenderMode mode, const RefShade* sh,
                   std::vector<uint16_t>* values) {
  const ViewGeometry geo(v, basis, box);
  AccumImage img(geo.width(), geo.height(), dp.bits);
  values->assign(uint64_t{img.width} * img.height, 0);
  for (uint32_t j = 0; j < geo.height(); ++j) {
    for (uint32_t i = 0; i < geo.width(); ++i) {
      Accum a;
      int64_t mv = -1;
      for (int64_t k = geo.k_lo(); k <= geo.k_hi(); ++k) {
        const Q16Point p = geo.Point(i, j, k);
        if (!geo.Inside(p)) continue;
        const uint16_t s = TrilinearSample(v, p);
        if (mode == RenderMode::kComposite) {
          dp.Sample(a, sh->Entry(m.entry(s), SampleGradient(v, p[0], p[1], p[2])));
        } else if (mv < 0 || (mode == RenderMode::kMip ? s > mv : s < mv)) {
          mv = s;
        }
      }
      if (mv >= 0) {
        dp.Sample(a, m.entry(static_cast<uint32_t>(mv)));
        (*values)[uint64_t{j} * img.width + i] = static_cast<uint16_t>(mv);
      }
      img.set(i, j, a);
    }
  }
  return img;
}

void ExpectSame(const AccumImage& want, const AccumImage& got, const std::string& what) {
  ASSERT_EQ(want.width, got.width) << what;
  ASSERT_EQ(want.height, got.height) << what;
  for (uint32_t v = 0; v < want.height; ++v) {
    for (uint32_t u = 0; u < want.width; ++u) {
      const Accum w = want.at(u, v), g = got.at(u, v);
      ASSERT_EQ(w, g) << what << " pixel (" << u << "," << v << "): want A " << w.a << " Cr "
                      << w.r << " got A " << g.a << " Cr " << g.r;
    }
  }
}

const char* ModeText(RenderMode m) { return RenderModeName(m); }

TEST(ShadeRender, AxisRendersMatchTheBruteForceContract) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  auto engine = MakeSoftwareRenderer();
  int n = 0;
  uint64_t skipped = 0;
  for (int bits : {8, 12, 16}) {
    for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
      const int vbits = 8 + static_cast<int>(rng() % 5);
      const Volume vol = BlobVolume(rng, 19, 17, 21, vbits);
      const MapTable map = BlobMap(rng, vbits);
      for (Direction d : AllDirections()) {
        for (RenderMode mode : {RenderMode::kComposite, RenderMode::kMip, RenderMode::kMinip}) {
          const bool box = rng() % 2;
          RenderParams p;
          p.dir = d;
          p.datapath = {bits, r};
          p.mode = mode;
          p.bbox = box ? BBox{{2, 1, 3}, {17, 15, 20}} : BBox::Whole(vol);
          RefShade sh;
          if (mode == RenderMode::kComposite) {
            p.shade = RandomSetup(rng, n++);
            std::array<double, 3> viewer = {0, 0, 0};  // minus the axis
            viewer[d.axis] = d.negative ? 1 : -1;
            sh = RefShade{MakeShadeTables(*p.shade, viewer), vbits, r};
          }
          std::vector<uint16_t> want_values;
          const AccumImage want =
              RefAxis(vol, map, d, p.bbox, p.datapath, mode, &sh, &want_values);
          for (bool skip : {false, true}) {
            p.skip = skip;
            const RenderResult got = engine->Render(vol, map, p);
            const std::string what = "seed " + std::to_string(seed) + " B=" +
                                     std::to_string(bits) + " " + RoundingName(r) + " " +
                                     d.Name() + " " + ModeText(mode) +
                                     (skip ? " skip" : " no-skip") + (box ? " box" : "");
            ExpectSame(want, got.accum, what);
            if (mode == RenderMode::kComposite) {
              EXPECT_TRUE(got.values.empty()) << what;
            } else {
              ASSERT_EQ(got.values, want_values) << what;
            }
            EXPECT_EQ(got.stats.samples_total, RayGeometry(vol, d, p.bbox).samples_total());
            if (!skip) {
              EXPECT_EQ(got.stats.samples_visited, got.stats.samples_total) << what;
            } else {
              skipped += got.stats.samples_total - got.stats.samples_visited;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(skipped, 0u) << "skipping never left a sample out: the test proves nothing of it";
}

TEST(ShadeRender, ViewRendersMatchTheBruteForceContract) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  auto engine = MakeSoftwareRenderer();
  int n = 0;
  uint64_t skipped = 0;
  for (int bits : {8, 12, 16}) {
    for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
      const int vbits = 8 + static_cast<int>(rng() % 5);
      const Volume vol = BlobVolume(rng, 18, 15, 17, vbits);
      const MapTable map = BlobMap(rng, vbits);
      for (int view = 0; view < 3; ++view) {
        const double az = static_cast<int>(rng() % 360) - 180.0;
        const double el = static_cast<int>(rng() % 170) - 85.0;
        const ViewBasis b = BasisFromAngles(az, el);
        for (RenderMode mode : {RenderMode::kComposite, RenderMode::kMip, RenderMode::kMinip}) {
          RenderParams p;
          p.view = b;
          p.datapath = {bits, r};
          p.mode = mode;
          p.bbox = rng() % 2 ? BBox{{1, 2, 0}, {16, 15, 13}} : BBox::Whole(vol);
          RefShade sh;
          if (mode == RenderMode::kComposite) {
            p.shade = RandomSetup(rng, n++);
            const double len = std::sqrt(double(b.d[0]) * b.d[0] + double(b.d[1]) * b.d[1] +
                                         double(b.d[2]) * b.d[2]);
            const std::array<double, 3> viewer = {-b.d[0] / len, -b.d[1] / len, -b.d[2] / len};
            sh = RefShade{MakeShadeTables(*p.shade, viewer), vbits, r};
          }
          std::vector<uint16_t> want_values;
          const AccumImage want =
              RefView(vol, map, b, p.bbox, p.datapath, mode, &sh, &want_values);
          for (bool skip : {false, true}) {
            p.skip = skip;
            const RenderResult got = engine->Render(vol, map, p);
            const std::string what = "seed " + std::to_string(seed) + " B=" +
                                     std::to_string(bits) + " " + RoundingName(r) + " view " +
                                     std::to_string(az) + "," + std::to_string(el) + " " +
                                     ModeText(mode) + (skip ? " skip" : " no-skip");
            ExpectSame(want, got.accum, what);
            if (mode != RenderMode::kComposite) {
              ASSERT_EQ(got.values, want_values) << what;
            }
            EXPECT_TRUE(got.stats.view) << what;
            if (!skip) {
              EXPECT_EQ(got.stats.samples_visited, got.stats.samples_total) << what;
            } else {
              skipped += got.stats.samples_total - got.stats.samples_visited;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(skipped, 0u) << "skipping never left a sample out: the test proves nothing of it";
}

TEST(ShadeRender, OnAVoxelTheViewEqualsTheAxis) {
  // --view 0,0 reads the voxels --dir +z reads and their own gradients:
  // the shaded images are the same integers.
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  const Volume vol = BlobVolume(rng, 16, 12, 10, 12);
  const MapTable map = BlobMap(rng, 12);
  auto engine = MakeSoftwareRenderer();
  RenderParams p;
  p.datapath = {12, Rounding::kNearest};
  p.shade = RandomSetup(rng, 1);
  const RenderResult axis = engine->Render(vol, map, p);
  p.view = BasisFromAngles(0, 0);
  const RenderResult view = engine->Render(vol, map, p);
  ExpectSame(axis.accum, view.accum, "seed " + std::to_string(seed) + " --view 0,0 vs --dir +z");
}

TEST(ShadeRender, ShadingOffIsTheUnshadedImage) {
  // A setup with nothing active takes the unshaded paths; gradient opacity
  // of all 128 goes through the shaded rays and must give the same image.
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  const Volume vol = BlobVolume(rng, 16, 16, 16, 8);
  const MapTable map = BlobMap(rng, 8);
  auto engine = MakeSoftwareRenderer();
  for (bool view : {false, true}) {
    RenderParams p;
    p.datapath = {16, Rounding::kNearest};
    if (view) p.view = BasisFromAngles(30, 20);
    const RenderResult plain = engine->Render(vol, map, p);
    auto s = std::make_shared<ShadeSetup>();
    s->gradient_opacity.assign(kMagEntries, 128);
    p.shade = s;
    ExpectSame(plain.accum, engine->Render(vol, map, p).accum,
               "seed " + std::to_string(seed) + (view ? " view" : " axis"));
    // And a real shading changes it (the test can fail).
    s->shade = true;
    const RenderResult shaded = engine->Render(vol, map, p);
    EXPECT_NE(plain.accum.data, shaded.accum.data);
  }
}

// The sphere test of the brief: lit from +x (and the viewer), bright on
// its +x side, dark (ambient only) on its -x side.
TEST(ShadeRender, ASphereLitFromPlusXIsBrightOnItsPlusXSide) {
  SphereOptions o;
  o.dims = {40, 40, 40};
  o.bits = 8;
  o.radius = 15;
  const Volume vol = GenerateSphere(o);
  MapTable map(8);
  const uint32_t inside = vol.at(20, 20, 20), outside = vol.at(0, 0, 0);
  ASSERT_GT(inside, outside);
  for (uint32_t i = 0; i < map.size(); ++i) {
    map.set_entry(i, i >= (inside + outside) / 2 ? PackEntry(255, 255, 255, 128) : 0);
  }
  auto s = std::make_shared<ShadeSetup>();
  s->shade = true;
  s->light = std::array<double, 3>{std::sqrt(0.5), 0, -std::sqrt(0.5)};
  for (bool maximum : {false, true}) {
    auto engine = maximum ? MakeMaximumRenderer() : MakeSoftwareRenderer();
    for (bool view : {false, true}) {
      RenderParams p;
      p.shade = s;
      if (view) p.view = BasisFromAngles(0, 0);
      const RenderResult res = engine->Render(vol, map, p);
      // Red at (x, 20) as a fraction of white.
      auto red = [&](uint32_t x) {
        if (maximum) return res.real.data[(uint64_t{20} * res.real.width + x) * 4];
        const double one = 255.0 * p.datapath.One() / 128;
        return res.accum.at(x, 20).r / one;
      };
      const std::string what = std::string(maximum ? "maximum" : "software") +
                               (view ? " --view 0,0" : " --dir +z");
      const double plus = red(20 + 12), minus = red(20 - 12), centre = red(20);
      EXPECT_GT(plus, 0.6) << what;                  // ka + kd cos(~30 deg) ~ 0.8
      EXPECT_LT(minus, 0.25) << what;                // ambient 0.2
      EXPECT_GT(minus, 0.15) << what;
      EXPECT_GT(centre, minus) << what;
    }
  }
}

TEST(ShadeRender, ViewerDirection) {
  RenderParams p;
  p.dir = Direction{2, false};
  EXPECT_EQ(ViewerDirection(p), (std::array<double, 3>{0, 0, -1}));
  p.dir = Direction{0, true};
  EXPECT_EQ(ViewerDirection(p), (std::array<double, 3>{1, 0, 0}));
  p.view = BasisFromAngles(90, 0);  // D = +x
  const std::array<double, 3> v = ViewerDirection(p);
  EXPECT_NEAR(v[0], -1, 1e-12);
  EXPECT_NEAR(v[1], 0, 1e-12);
  // Spacing weighs D: D = (1, 0, 1), spacing (1, 1, 3) -> -(1, 0, 3) / sqrt 10.
  p.view = ViewBasis{{65536, 0, -65536}, {0, 65536, 0}, {65536, 0, 65536}};
  auto s = std::make_shared<ShadeSetup>();
  s->spacing = {1, 1, 3};
  p.shade = s;
  const std::array<double, 3> w = ViewerDirection(p);
  EXPECT_NEAR(w[0], -1 / std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(w[2], -3 / std::sqrt(10.0), 1e-12);
}

TEST(ShadeRender, MipWithShadingOrAThresholdIsRefused) {
  const Volume vol(4, 4, 4, 8);
  const MapTable map(8);
  auto engine = MakeSoftwareRenderer();
  RenderParams p;
  p.mode = RenderMode::kMip;
  auto s = std::make_shared<ShadeSetup>();
  s->shade = true;
  p.shade = s;
  EXPECT_THROW(engine->Render(vol, map, p), UsageError);
  s->shade = false;
  s->gradient_opacity.assign(kMagEntries, 64);
  EXPECT_THROW(engine->Render(vol, map, p), UsageError);
  p.shade = nullptr;
  p.ert_threshold = 0.5;
  p.mode = RenderMode::kMinip;
  try {
    engine->Render(vol, map, p);
    ADD_FAILURE() << "accepted --ert-threshold with minip";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--ert-threshold"), std::string::npos) << e.what();
  }
  p.ert_threshold = 0;
  EXPECT_NO_THROW(engine->Render(vol, map, p));
}

// ---------------------------------------------------------------- maximum

// Finished colour c = C / (255 ONE / 128) of the fixed point, the real one
// as it is.
double FixedColour(const AccumImage& a, uint64_t i, int c) {
  const double one = 255.0 * (1u << (a.bits - 1)) / 128;
  return a.data[i * 4 + c] / one;
}

TEST(ShadeRender, MaximumShadedIsCloseToTheFixedPointAt16Bits) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  SphereOptions o;
  o.dims = {48, 48, 48};
  o.bits = 12;
  const Volume vol = GenerateSphere(o);
  MapTable map(12);
  // A soft ramp, so that many samples along a ray contribute.
  for (uint32_t i = 0; i < map.size(); ++i) {
    const uint32_t a = i < 1000 ? 0 : std::min<uint32_t>(128, (i - 1000) / 24);
    map.set_entry(i, PackEntry(230, 160 + i % 60, 90, a));
  }
  auto fixed = MakeSoftwareRenderer();
  auto maximum = MakeMaximumRenderer();
  for (bool view : {false, true}) {
    RenderParams p;
    p.datapath = {16, Rounding::kNearest};
    // Shading (a random light, default material) and a smooth
    // gradient-opacity ramp: a random table's neighbours differ by up to
    // 1.0, and the fixed point reads the floor's entry where maximum
    // interpolates.
    // The light: a headlight or 45 degrees off +z's viewer. (A light from
    // behind puts a step into Blinn-Phong itself: where n . L crosses 0,
    // n . H may be near 1, and Fs jumps from 0 to ks; a cell's centre on
    // the other side of the terminator then differs by that step.)
    auto s = RandomSetup(rng, 0);
    s->light.reset();
    if (rng() % 2) s->light = std::array<double, 3>{std::sqrt(0.5), 0, -std::sqrt(0.5)};
    s->material = Material{};
    s->two_sided = false;  // its flip where n . V crosses 0 is a step too
    s->gradient_opacity.resize(kMagEntries);
    for (uint32_t m = 0; m < kMagEntries; ++m) {
      s->gradient_opacity[m] = static_cast<uint8_t>(std::min<uint32_t>(128, 32 + m / 2));
    }
    p.shade = s;
    if (view) p.view = BasisFromAngles(35, -20);
    const RenderResult f = fixed->Render(vol, map, p);
    const RenderResult m = maximum->Render(vol, map, p);
    RenderParams plain = p;
    plain.shade = nullptr;
    const RenderResult u = maximum->Render(vol, map, plain);
    const RenderResult uf = fixed->Render(vol, map, plain);
    double worst_plain = 0;
    ASSERT_EQ(f.accum.width, m.real.width);
    double err = 0, worst = 0, unshaded = 0;
    const uint64_t n = uint64_t{m.real.width} * m.real.height;
    for (uint64_t i = 0; i < n; ++i) {
      for (int c = 0; c < 4; ++c) {
        const double fc = c == 3 ? f.accum.data[i * 4 + 3] / double(1u << 15)
                                 : FixedColour(f.accum, i, c);
        const double d = std::fabs(fc - m.real.data[i * 4 + c]);
        err += d;
        worst = std::max(worst, d);
        unshaded += std::fabs(u.real.data[i * 4 + c] - m.real.data[i * 4 + c]);
        const double fu = c == 3 ? uf.accum.data[i * 4 + 3] / double(1u << 15)
                                 : FixedColour(uf.accum, i, c);
        worst_plain = std::max(worst_plain, std::fabs(fu - u.real.data[i * 4 + c]));
      }
    }
    err /= 4.0 * n;
    unshaded /= 4.0 * n;
    const std::string what = "seed " + std::to_string(seed) + (view ? " view" : " axis");
    // The map's 2-degree cells and the factors' 1/128 steps, no more.
    std::printf("%s: mean %.5f worst %.4f unshaded %.5f worst unshaded pair %.4f\n", what.c_str(), err, worst, unshaded, worst_plain);
    EXPECT_LT(err, 0.004) << what << " worst " << worst;
    // The worst pixel: the cells and a specular lobe's slope (0.084 seen
    // along an axis over many seeds); at an angle the unshaded pair's own
    // worst (the 8-bit weights at the silhouette, 0.19) comes first.
    EXPECT_LT(worst, (view ? worst_plain : 0.0) + 0.12) << what;
    // Against the unshaded image the difference is many times that.
    EXPECT_GT(unshaded, 10 * err) << what;
  }
}

TEST(ShadeRender, MaximumMipValuesAreTheFixedPointOnes) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  const Volume vol = BlobVolume(rng, 20, 18, 16, 8);
  const MapTable map = BlobMap(rng, 8);
  auto fixed = MakeSoftwareRenderer();
  auto maximum = MakeMaximumRenderer();
  for (RenderMode mode : {RenderMode::kMip, RenderMode::kMinip}) {
    for (bool view : {false, true}) {
      for (bool skip : {false, true}) {
        RenderParams p;
        p.mode = mode;
        p.skip = skip;
        p.datapath = {16, Rounding::kTrunc};
        p.dir = Direction{1, true};
        if (view) p.view = BasisFromAngles(-40, 25);
        const RenderResult f = fixed->Render(vol, map, p);
        const RenderResult m = maximum->Render(vol, map, p);
        const std::string what = "seed " + std::to_string(seed) + " " + ModeText(mode) +
                                 (view ? " view" : " axis") + (skip ? " skip" : "");
        ASSERT_EQ(m.values.size(), f.values.size()) << what;
        int worst = 0;
        for (size_t i = 0; i < f.values.size(); ++i) {
          worst = std::max(worst, std::abs(int(f.values[i]) - int(m.values[i])));
        }
        // Along an axis m is a voxel for both; at an angle the integer
        // value keeps 8 of the 16 fraction bits (under one level of 8-bit
        // data an axis) and rounds.
        if (view) {
          EXPECT_LE(worst, 3) << what;
        } else {
          EXPECT_EQ(worst, 0) << what;
          // ... and A = a_d, C = X_d a_d of m's entry.
          for (size_t i = 0; i < f.values.size(); ++i) {
            const uint32_t e = map.entry(m.values[i]);
            const double a = EntryA(e) / 128.0;
            ASSERT_DOUBLE_EQ(m.real.data[i * 4 + 3], a) << what << " pixel " << i;
            ASSERT_DOUBLE_EQ(m.real.data[i * 4 + 0], EntryR(e) / 255.0 * a) << what;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace vrc::host
