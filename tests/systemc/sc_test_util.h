// Helpers of the SystemC engine's tests: renders a scene by the SystemC
// engine and by the fixed-point software engine and compares accumulators.
#ifndef VRC_TESTS_SYSTEMC_SC_TEST_UTIL_H_
#define VRC_TESTS_SYSTEMC_SC_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "host/renderer.h"
#include "host/systemc_engine.h"
#include "tests/host/test_util.h"

namespace vrc::test {

// The first pixel whose accumulators differ, as text, or "" when identical.
inline std::string FirstDifference(const host::AccumImage& a, const host::AccumImage& b) {
  if (a.width != b.width || a.height != b.height) {
    return "sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
           " vs " + std::to_string(b.width) + "x" + std::to_string(b.height);
  }
  for (uint32_t v = 0; v < a.height; ++v) {
    for (uint32_t u = 0; u < a.width; ++u) {
      const host::Accum x = a.at(u, v), y = b.at(u, v);
      if (x != y) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "pixel (%u, %u): systemc (%u %u %u %u) software (%u %u %u %u)", u, v,
                      x.r, x.g, x.b, x.a, y.r, y.g, y.b, y.a);
        return buf;
      }
    }
  }
  return "";
}

// Random scenes of every built width, both roundings, all six directions,
// with and without a box, through `board`: identical to software.
inline void CheckRandomScenes(host::BoardKind board, uint32_t nx, uint32_t ny, uint32_t nz) {
  std::mt19937 rng(Seed());
  host::SystemcOptions o;
  o.board = board;
  auto sc = host::MakeSystemcRenderer(o);
  auto sw = host::MakeSoftwareRenderer();
  uint64_t nonzero = 0;
  for (int bits : host::SystemcWidths()) {
    const host::Volume vol = RandomVolume(rng, nx, ny, nz, bits);
    const host::MapTable map = RandomMap(rng, bits);
    for (host::Rounding r : {host::Rounding::kTrunc, host::Rounding::kNearest}) {
      for (const host::Direction& d : host::AllDirections()) {
        for (bool box : {false, true}) {
          host::RenderParams p;
          p.dir = d;
          p.datapath.bits = bits;
          p.datapath.rounding = r;
          if (box) {
            p.bbox.lo = {1, 2, 1};
            p.bbox.hi = {nx - 1, ny, nz - 2};
          }
          const host::RenderResult a = sc->Render(vol, map, p);
          const host::RenderResult b = sw->Render(vol, map, p);
          const std::string diff = FirstDifference(a.accum, b.accum);
          ASSERT_EQ(diff, "") << "bits " << bits << " " << host::RoundingName(r) << " "
                              << d.Name() << (box ? " box" : "");
          EXPECT_GT(a.stats.modeled_seconds, 0);
          for (uint16_t x : a.accum.data) nonzero += x != 0;
        }
      }
    }
  }
  // A board that returned zeros everywhere would match an all-zero software
  // image; the random scenes are not that.
  EXPECT_GT(nonzero, 1000u);
}

}  // namespace vrc::test

#endif  // VRC_TESTS_SYSTEMC_SC_TEST_UTIL_H_
