// The RTL engine on the ray-interleaved core (host/rtl_il_engine.h, the
// board of rtl/il/) against the fixed-point software engine: identical
// accumulators, integer for integer, and the bus traffic of the interleaved
// protocol (one CLEAR a group of 16 rays, one write a sample).
#include "host/rtl_il_engine.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "host/empty_space.h"
#include "host/error.h"
#include "host/generate.h"
#include "host/renderer.h"
#include "host/rtl_engine.h"
#include "sim/board.h"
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

constexpr uint32_t kSlots = 16;

std::string FirstDifference(const AccumImage& a, const AccumImage& b) {
  if (a.width != b.width || a.height != b.height) return "sizes differ";
  for (uint32_t v = 0; v < a.height; ++v) {
    for (uint32_t u = 0; u < a.width; ++u) {
      const host::Accum x = a.at(u, v), y = b.at(u, v);
      if (x != y) {
        return "pixel (" + std::to_string(u) + ", " + std::to_string(v) +
               "): interleaved A " + std::to_string(x.a) + " Cr " +
               std::to_string(x.r) + " Cg " + std::to_string(x.g) + " Cb " +
               std::to_string(x.b) + ", software A " + std::to_string(y.a) +
               " Cr " + std::to_string(y.r) + " Cg " + std::to_string(y.g) +
               " Cb " + std::to_string(y.b);
      }
    }
  }
  return "";
}

bool AnyNonZero(const AccumImage& a) {
  for (uint16_t x : a.data) {
    if (x) return true;
  }
  return false;
}

std::unique_ptr<host::Renderer> Interleaved() {
  host::RtlOptions o;
  o.core = "interleaved";
  return host::MakeRtlRenderer(o);
}

// Groups of up to 16 pixels in the rows of g.
uint64_t Groups(const host::RayGeometry& g) {
  return uint64_t{g.v1 - g.v0} * ((g.u1 - g.u0 + kSlots - 1) / kSlots);
}

TEST(RtlIlEngine, BoardIsTheInterleavedCore) {
  for (int bits : {8, 12, 16}) {
    ASSERT_TRUE(host::RtlInterleavedWidthAvailable(bits)) << bits;
    const uint32_t id = host::RtlInterleavedBoardId(bits);
    EXPECT_EQ(id >> 16, 0x5652u) << bits;
    EXPECT_EQ(id & 0x1f, static_cast<uint32_t>(bits));
    EXPECT_EQ((id >> 5) & 7, 4u) << "log2 of 16 ray slots, B " << bits;
    // The single core's board says no slots: the two are different models.
    auto single = sim::MakeBoard(bits);
    ASSERT_NE(single, nullptr);
    EXPECT_EQ((single->Read(0x00) >> 5) & 7, 0u) << bits;
  }
  EXPECT_FALSE(host::RtlInterleavedWidthAvailable(7));
  EXPECT_EQ(host::RtlInterleavedBoardId(7), 0u);
}

TEST(RtlIlEngine, MatchesSoftwareOnRandomScenes) {
  std::mt19937 rng(test::Seed());
  auto il = Interleaved();
  auto sw = host::MakeSoftwareRenderer();
  // 21 wide along x: groups of 16 and of 5 in the rows of the z views.
  const Volume vol = test::RandomVolume(rng, 21, 11, 9, 8);
  const MapTable map = test::RandomMap(rng, 8);
  BBox box;
  box.lo = {2, 1, 3};
  box.hi = {20, 9, 7};
  for (int bits : {8, 12, 16}) {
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
            const RenderResult a = il->Render(vol, map, p);
            const RenderResult b = sw->Render(vol, map, p);
            const std::string where = "B " + std::to_string(bits) + " " +
                                      RoundingName(r) + " " + d.Name() +
                                      (with_box ? " bbox" : "") +
                                      (skip ? " skip" : " brute");
            ASSERT_EQ(FirstDifference(a.accum, b.accum), "") << where;
            ASSERT_TRUE(AnyNonZero(a.accum)) << where;
            EXPECT_EQ(a.engine, "rtl");
            EXPECT_EQ(a.stats.samples_total, b.stats.samples_total) << where;
            if (!skip) {
              // One write a sample, a CLEAR a group of 16 rays, the table and
              // the control word; two reads a ray and two of the ID.
              const host::RayGeometry g(
                  vol, d, p.bbox.empty() ? BBox::Whole(vol) : p.bbox);
              EXPECT_EQ(a.stats.samples_visited, g.samples_total()) << where;
              EXPECT_EQ(a.stats.bus_writes,
                        g.samples_total() + Groups(g) + map.size() + 1)
                  << where;
              EXPECT_EQ(a.stats.bus_reads, 2 * g.rays() + 2) << where;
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

// Blocks the map makes empty and opacity that reaches ONE: skipping leaves
// out samples, the image stays the software engine's, and the samples sent
// are exactly the single engine's (the same runs, A read at the same points).
TEST(RtlIlEngine, SkippingMatchesSoftwareAndSingleCore) {
  std::mt19937 rng(test::Seed());
  Volume vol(40, 40, 48, 8);  // rays longer than the 32 between reads of A
  for (uint32_t z = 0; z < vol.nz(); ++z) {
    for (uint32_t y = 0; y < vol.ny(); ++y) {
      for (uint32_t x = 0; x < vol.nx(); ++x) {
        // Every other 8-block along x and z is empty (value 0).
        const bool empty = ((x / 8) + (z / 8)) % 2 == 0;
        vol.at(x, y, z) = empty ? 0 : static_cast<uint16_t>(1 + rng() % 255);
      }
    }
  }
  MapTable map = test::RandomMap(rng, 8);
  map.set_entry(0, host::PackEntry(200, 100, 50, 0));  // transparent
  for (uint32_t v = 200; v < 256; ++v) {
    map.set_entry(v, host::PackEntry(rng() % 256, rng() % 256, rng() % 256, 128));
  }
  auto il = Interleaved();
  auto single = host::MakeRtlRenderer();
  auto sw = host::MakeSoftwareRenderer();
  for (int bits : {8, 16}) {
    for (const host::Direction d : host::AllDirections()) {
      RenderParams p;
      p.dir = d;
      p.datapath = host::Datapath{bits, Rounding::kNearest};
      p.threads = 1;
      p.skip = true;
      const RenderResult a = il->Render(vol, map, p);
      const RenderResult b = sw->Render(vol, map, p);
      const RenderResult c = single->Render(vol, map, p);
      const std::string where = "B " + std::to_string(bits) + " " + d.Name();
      ASSERT_EQ(FirstDifference(a.accum, b.accum), "") << where;
      EXPECT_LT(a.stats.samples_visited, a.stats.samples_total / 2) << where;
      EXPECT_EQ(a.stats.samples_visited, c.stats.samples_visited) << where;
      // Opaque rays exist: A = ONE somewhere.
      bool opaque = false;
      for (uint32_t i = 3; i < a.accum.data.size(); i += 4) {
        opaque = opaque || a.accum.data[i] == (1u << (bits - 1));
      }
      EXPECT_TRUE(opaque) << where;
    }
  }
}

TEST(RtlIlEngine, PaperSphere64IdenticalToSoftware) {
  host::SphereOptions o;
  o.dims = {64, 64, 64};  // 16 bits, radius 32, 60000 in, 10000 out
  const Volume vol = host::GenerateSphere(o);
  ASSERT_EQ(vol.at(32, 32, 32), 60000);
  ASSERT_EQ(vol.at(0, 0, 0), 10000);
  MapTable map(16);
  for (uint32_t v = 0; v < map.size(); ++v) {
    map.set_entry(v, v >= 30000 ? host::PackEntry(255, 160, 40, 24)
                                : host::PackEntry(40, 60, 255, 1));
  }
  RenderParams p;
  p.skip = false;
  p.threads = 2;
  for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
    p.datapath = host::Datapath{12, r};
    const RenderResult a = Interleaved()->Render(vol, map, p);
    const RenderResult b = host::MakeSoftwareRenderer()->Render(vol, map, p);
    EXPECT_EQ(FirstDifference(a.accum, b.accum), "") << RoundingName(r);
    const uint64_t n = uint64_t{64} * 64 * 64;
    EXPECT_EQ(a.stats.samples_visited, n);
    EXPECT_GT(a.accum.at(32, 32).a, 0u);
    // One sample a clock, near enough: the table upload (2 clocks an entry
    // on each of the two boards) and under a quarter more. A driver that
    // waited for each ray's previous sample (about 12 clocks) is far above.
    EXPECT_LT(a.stats.cycles, 2 * 3 * uint64_t{map.size()} + n + n / 4)
        << RoundingName(r);
    std::printf("sphere 64 %s: %.3f s, %.2f M samples/s, %llu cycles\n",
                RoundingName(r), a.stats.seconds,
                a.stats.samples_visited / a.stats.seconds / 1e6,
                static_cast<unsigned long long>(a.stats.cycles));
  }
}

TEST(RtlIlEngine, ThreadsGiveTheSameImage) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 18, 12, 10, 8);
  const MapTable map = test::RandomMap(rng, 8);
  RenderParams p;
  p.datapath = host::Datapath{12, Rounding::kNearest};
  p.threads = 1;
  const RenderResult one = Interleaved()->Render(vol, map, p);
  p.threads = 2;
  const RenderResult two = Interleaved()->Render(vol, map, p);
  EXPECT_EQ(FirstDifference(one.accum, two.accum), "");
  EXPECT_EQ(one.stats.samples_visited, two.stats.samples_visited);
}

TEST(RtlIlEngine, WidthNotAllowedFailsWithError) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 4, 4, 4, 8);
  const MapTable map = test::RandomMap(rng, 8);
  const char* old = std::getenv("VRC_RTL_WIDTHS");
  const std::string saved = old ? old : "";
  ::setenv("VRC_RTL_WIDTHS", "8,16", 1);
  EXPECT_FALSE(host::RtlInterleavedWidthAvailable(12));
  RenderParams p;
  p.datapath.bits = 12;
  std::string what;
  try {
    Interleaved()->Render(vol, map, p);
  } catch (const host::Error& e) {
    what = e.what();
  }
  p.datapath.bits = 8;
  EXPECT_NO_THROW(Interleaved()->Render(vol, map, p));
  if (old) {
    ::setenv("VRC_RTL_WIDTHS", saved.c_str(), 1);
  } else {
    ::unsetenv("VRC_RTL_WIDTHS");
  }
  EXPECT_NE(what.find("12"), std::string::npos) << "no Error naming 12: " << what;
}

TEST(RtlIlEngine, RefusesWhatOnlyTheSingleCoreModels) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 4, 4, 4, 8);
  const MapTable map = test::RandomMap(rng, 8);
  RenderParams p;
  host::RtlOptions o;
  o.core = "interleaved";
  o.inject = true;
  EXPECT_THROW(host::MakeRtlRenderer(o)->Render(vol, map, p), host::Error);
  o.inject = false;
  o.trace_window.on = true;
  EXPECT_THROW(host::MakeRtlRenderer(o)->Render(vol, map, p), host::Error);
  o.trace_window.on = false;
  EXPECT_NO_THROW(host::MakeRtlRenderer(o)->Render(vol, map, p));
}

}  // namespace
}  // namespace vrc
