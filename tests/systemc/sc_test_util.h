// SPDX-License-Identifier: MIT
// Helpers of the SystemC engine's tests: renders a scene by the SystemC
// engine and by the fixed-point software engine and compares accumulators.
#ifndef VRC_TESTS_SYSTEMC_SC_TEST_UTIL_H_
#define VRC_TESTS_SYSTEMC_SC_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "host/engines/systemc/systemc_engine.h"
#include "tests/contract_anchors.h"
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

// The loop's work on the systemc engine: skipping and the early stop asked
// for, the board still gets every sample of every ray (as the 1998 driver
// sent them; Table 1 is brute force), so the image is the brute-force one
// and nothing is lossy; a map the board holds already is not uploaded again.
inline void CheckBruteForceAndTable(host::BoardKind board) {
  std::mt19937 rng(Seed());
  host::SystemcOptions o;
  o.board = board;
  auto sc = host::MakeSystemcRenderer(o);
  auto sw = host::MakeSoftwareRenderer();
  const host::Volume vol = RandomVolume(rng, 9, 8, 7, 12);
  host::MapTable map = RandomMap(rng, 12);
  for (uint32_t i = 0; i < map.size() / 2; ++i) map.set_entry(i, 0);  // empty space to skip
  for (int view = 0; view < 3; ++view) {
    host::RenderParams p;
    if (view == 2) {
      p.view = host::BasisFromAngles(30, 20);
    } else {
      p.dir = host::ParseDirection(view == 0 ? "+x" : "-y", "dir");
    }
    p.skip = true;
    p.ert_threshold = 0.5;
    const host::RenderResult r = sc->Render(vol, map, p);
    EXPECT_EQ(host::LastUploadModeledSeconds() > 0, view == 0) << "view " << view;
    p.skip = false;
    p.ert_threshold = 0;
    const host::RenderResult want = sw->Render(vol, map, p);
    EXPECT_EQ(FirstDifference(r.accum, want.accum), "") << "view " << view;
    EXPECT_EQ(r.engine, "systemc");
    EXPECT_FALSE(r.stats.lossy);
    EXPECT_EQ(r.stats.samples_visited, want.stats.samples_total) << "view " << view;
    EXPECT_GT(r.stats.modeled_seconds, 0);
  }
}

// A render's figures are its own: the same scene rendered again in the
// process, after a render of another view, gives the same statistics
// (within a picosecond a transaction), whether or not the table was
// uploaded first.
inline void CheckRepeatable(host::BoardKind board) {
  std::mt19937 rng(Seed());
  host::SystemcOptions o;
  o.board = board;
  auto sc = host::MakeSystemcRenderer(o);
  const host::Volume vol = RandomVolume(rng, 12, 11, 10, 12);
  const host::MapTable map = RandomMap(rng, 12);
  host::RenderParams a, b;
  a.dir = host::ParseDirection("-y", "dir");
  b.view = host::BasisFromAngles(30, 20);
  const host::RenderResult first = sc->Render(vol, map, a);  // uploads the table
  sc->Render(vol, map, b);
  const host::RenderResult again = sc->Render(vol, map, a);
  EXPECT_EQ(again.stats.bus_writes, first.stats.bus_writes);
  EXPECT_EQ(again.stats.bus_reads, first.stats.bus_reads);
  const double slack = 1e-12 * static_cast<double>(first.stats.bus_writes + first.stats.bus_reads);
  EXPECT_NEAR(again.stats.modeled_seconds, first.stats.modeled_seconds, slack)
      << "first " << first.stats.modeled_seconds << " s, again " << again.stats.modeled_seconds
      << " s";
  EXPECT_GT(first.stats.modeled_seconds, 0);
}

// The contract's "More anchors" table (literal numbers) through `board`: a
// 5 x 3 face of rays along +z, each meeting entries 0, 1, 2, 3 (the table's
// four) in order; a box of depth k (1 .. 4) stops them after k samples. A
// width the table needs but the build lacks fails.
inline void CheckAnchors(host::BoardKind board) {
  host::SystemcOptions o;
  o.board = board;
  auto sc = host::MakeSystemcRenderer(o);
  host::Volume vol(5, 3, 4, 8);
  for (uint32_t z = 0; z < 4; ++z) {
    for (uint32_t y = 0; y < 3; ++y) {
      for (uint32_t x = 0; x < 5; ++x) vol.at(x, y, z) = static_cast<uint16_t>(z);
    }
  }
  host::MapTable map(8);
  for (int i = 0; i < 4; ++i) {
    const AnchorEntry& e = kAnchorEntries[i];
    map.set_entry(i, host::PackEntry(e.r, e.g, e.b, e.a));
  }
  for (const AnchorRow& row : kAnchorRows) {
    ASSERT_TRUE(host::SystemcWidthAvailable(row.bits))
        << "no SystemC board of B = " << row.bits << " built (VRC_SC_WIDTHS)";
    for (uint32_t k = 1; k <= 4; ++k) {
      host::RenderParams p;
      p.dir = host::Direction{2, false};
      p.bbox.lo = {0, 0, 0};
      p.bbox.hi = {5, 3, k};
      p.datapath.bits = row.bits;
      p.datapath.rounding = row.nearest ? host::Rounding::kNearest : host::Rounding::kTrunc;
      const host::RenderResult r = sc->Render(vol, map, p);
      const AnchorState& w = row.after[k - 1];
      for (uint32_t v = 0; v < 3; ++v) {
        for (uint32_t u = 0; u < 5; ++u) {
          const host::Accum g = r.accum.at(u, v);
          EXPECT_EQ(g, (host::Accum{w.r, w.g, w.b, w.a}))
              << host::BoardName(board) << " board " << AnchorName(row, k - 1) << " pixel ("
              << u << "," << v << "): got A " << g.a << " Cr " << g.r << " Cg " << g.g
              << " Cb " << g.b;
        }
      }
    }
  }
}

}  // namespace vrc::test

#endif  // VRC_TESTS_SYSTEMC_SC_TEST_UTIL_H_
