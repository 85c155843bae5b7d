// The RTL engine (Verilated board over the emulated PCI bus) against the
// fixed-point software engine: identical accumulators, integer for integer.
#include "host/rtl_engine.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "host/error.h"
#include "host/generate.h"
#include "host/renderer.h"
#include "tests/host/test_util.h"

namespace vrc {
namespace {

using host::AccumImage;
using host::BBox;
using host::MapTable;
using host::RenderParams;
using host::RenderResult;
using host::Rounding;
using host::Volume;

// The first pixel where two images differ, or "" when they are identical.
std::string FirstDifference(const AccumImage& a, const AccumImage& b) {
  if (a.width != b.width || a.height != b.height) return "sizes differ";
  for (uint32_t v = 0; v < a.height; ++v) {
    for (uint32_t u = 0; u < a.width; ++u) {
      const host::Accum x = a.at(u, v), y = b.at(u, v);
      if (x != y) {
        return "pixel (" + std::to_string(u) + ", " + std::to_string(v) +
               "): rtl A " + std::to_string(x.a) + " Cr " + std::to_string(x.r) +
               " Cg " + std::to_string(x.g) + " Cb " + std::to_string(x.b) +
               ", software A " + std::to_string(y.a) + " Cr " +
               std::to_string(y.r) + " Cg " + std::to_string(y.g) + " Cb " +
               std::to_string(y.b);
      }
    }
  }
  return "";
}

std::vector<int> TestedWidths() {
  std::vector<int> w;
  for (int b : {8, 12, 16}) {
    if (host::RtlWidthAvailable(b)) w.push_back(b);
  }
  return w;
}

TEST(RtlEngine, BuildsTheStandardWidths) {
  // The build's VRC_RTL_WIDTHS must include 8, 12 and 16 for the rest of
  // this suite to mean anything.
  EXPECT_EQ(TestedWidths(), (std::vector<int>{8, 12, 16}));
}

TEST(RtlEngine, MatchesSoftwareOnRandomScenes) {
  std::mt19937 rng(test::Seed());
  auto rtl = host::MakeRtlRenderer();
  auto sw = host::MakeSoftwareRenderer();
  const Volume vol = test::RandomVolume(rng, 13, 11, 9, 8);
  const MapTable map = test::RandomMap(rng, 8);
  BBox box;
  box.lo = {2, 1, 3};
  box.hi = {11, 9, 7};
  for (int bits : TestedWidths()) {
    for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
      for (const host::Direction d : host::AllDirections()) {
        for (bool with_box : {false, true}) {
          for (bool skip : {false, true}) {
            RenderParams p;
            p.dir = d;
            p.datapath = host::Datapath{bits, r};
            p.bbox = with_box ? box : BBox{};
            p.skip = skip;
            p.threads = 1;
            const RenderResult a = rtl->Render(vol, map, p);
            const RenderResult b = sw->Render(vol, map, p);
            const std::string where = "B " + std::to_string(bits) + " " +
                                      RoundingName(r) + " " + d.Name() +
                                      (with_box ? " bbox" : "") +
                                      (skip ? " skip" : " brute");
            ASSERT_EQ(FirstDifference(a.accum, b.accum), "") << where;
            EXPECT_EQ(a.engine, "rtl");
            EXPECT_EQ(a.stats.samples_total, b.stats.samples_total) << where;
            if (!skip) {
              // One write a sample, a clear a ray, the table and the
              // control word; two reads a ray and the ID.
              const host::RayGeometry g(vol, d, p.bbox.empty() ? BBox::Whole(vol) : p.bbox);
              EXPECT_EQ(a.stats.samples_visited, g.samples_total()) << where;
              EXPECT_EQ(a.stats.bus_writes,
                        g.samples_total() + g.rays() + map.size() + 1) << where;
              EXPECT_EQ(a.stats.bus_reads, 2 * g.rays() + 1) << where;
              EXPECT_GT(a.stats.cycles, a.stats.bus_writes) << where;
            } else {
              EXPECT_LE(a.stats.samples_visited, a.stats.samples_total) << where;
            }
          }
        }
      }
    }
  }
}

TEST(RtlEngine, SixteenBitRandomMapMatches) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 7, 6, 20, 16);
  const MapTable map = test::RandomMap(rng, 16);
  RenderParams p;
  p.datapath = host::Datapath{16, Rounding::kNearest};
  p.skip = false;
  p.threads = 2;
  const RenderResult a = host::MakeRtlRenderer()->Render(vol, map, p);
  const RenderResult b = host::MakeSoftwareRenderer()->Render(vol, map, p);
  EXPECT_EQ(FirstDifference(a.accum, b.accum), "");
}

TEST(RtlEngine, PaperSphereIdenticalToSoftware) {
  host::SphereOptions o;  // 128^3, 16 bits, radius 64, 60000 in, 10000 out
  const Volume vol = host::GenerateSphere(o);
  ASSERT_EQ(vol.nx(), 128u);
  ASSERT_EQ(vol.at(64, 64, 64), 60000);
  ASSERT_EQ(vol.at(0, 0, 0), 10000);
  // Outside faint blue, inside a half-transparent orange.
  MapTable map(16);
  for (uint32_t v = 0; v < map.size(); ++v) {
    map.set_entry(v, v >= 30000 ? host::PackEntry(255, 160, 40, 24)
                                : host::PackEntry(40, 60, 255, 1));
  }
  RenderParams p;
  p.skip = false;
  p.threads = 0;
  for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
    p.datapath = host::Datapath{12, r};
    const RenderResult a = host::MakeRtlRenderer()->Render(vol, map, p);
    const RenderResult b = host::MakeSoftwareRenderer()->Render(vol, map, p);
    EXPECT_EQ(FirstDifference(a.accum, b.accum), "") << RoundingName(r);
    EXPECT_EQ(a.stats.samples_visited, uint64_t{128} * 128 * 128);
    // The centre ray crosses the sphere: not transparent, not saturated out.
    EXPECT_GT(a.accum.at(64, 64).a, 0u);
    std::printf("sphere %s: %.3f s, %.1f M samples/s, %llu cycles\n",
                RoundingName(r), a.stats.seconds,
                a.stats.samples_visited / a.stats.seconds / 1e6,
                static_cast<unsigned long long>(a.stats.cycles));
  }
}

TEST(RtlEngine, ThreadsGiveTheSameImage) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 16, 12, 10, 8);
  const MapTable map = test::RandomMap(rng, 8);
  RenderParams p;
  p.datapath = host::Datapath{12, Rounding::kNearest};
  p.threads = 1;
  const RenderResult one = host::MakeRtlRenderer()->Render(vol, map, p);
  p.threads = 2;
  const RenderResult two = host::MakeRtlRenderer()->Render(vol, map, p);
  EXPECT_EQ(FirstDifference(one.accum, two.accum), "");
  EXPECT_EQ(one.stats.samples_visited, two.stats.samples_visited);
}

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) {
      ::setenv(name_, old_.c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

TEST(RtlEngine, WidthNotBuiltFailsWithError) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 4, 4, 4, 8);
  const MapTable map = test::RandomMap(rng, 8);
  ScopedEnv env("VRC_RTL_WIDTHS", "8,16");
  EXPECT_EQ(host::RtlWidths(), (std::vector<int>{8, 16}));
  EXPECT_FALSE(host::RtlWidthAvailable(12));
  RenderParams p;
  p.datapath.bits = 12;
  try {
    host::MakeRtlRenderer()->Render(vol, map, p);
    FAIL() << "rendered at a width that is not built";
  } catch (const host::Error& e) {
    EXPECT_NE(std::string(e.what()).find("12"), std::string::npos) << e.what();
  }
  p.datapath.bits = 8;
  EXPECT_NO_THROW(host::MakeRtlRenderer()->Render(vol, map, p));
}

TEST(RtlEngine, BadWidthListIsAnError) {
  ScopedEnv env("VRC_RTL_WIDTHS", "8,twelve");
  EXPECT_THROW(host::RtlWidths(), host::Error);
}

TEST(RtlEngine, TracesToFst) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 4, 4, 6, 8);
  const MapTable map = test::RandomMap(rng, 8);
  test::TempDir dir;
  host::RtlOptions o;
  o.trace_path = dir.File("ray.fst");
  RenderParams p;
  p.datapath.bits = 12;
  host::MakeRtlRenderer(o)->Render(vol, map, p);
  ASSERT_TRUE(std::filesystem::exists(o.trace_path));
  EXPECT_GT(std::filesystem::file_size(o.trace_path), 1000u);
  o.trace_path = dir.File("ray.vcd");
  EXPECT_THROW(host::MakeRtlRenderer(o)->Render(vol, map, p), host::Error);
  EXPECT_FALSE(std::filesystem::exists(o.trace_path));
}

}  // namespace
}  // namespace vrc
