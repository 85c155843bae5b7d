// SPDX-License-Identifier: MIT
// The improved board through the SystemC engine: bit-exact with the software
// engine (odd ray lengths, odd voxel totals, images of several passes), and
// far faster than the 1998 board on the paper's sphere.
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>

#include "host/driver/bus_timing.h"
#include "host/io/generate.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/engines/systemc/systemc_engine.h"
#include "tests/systemc/sc_test_util.h"

namespace vrc::host {
namespace {

// The contract's anchors, literal numbers, not the software engine's.
TEST(SystemcImprovedBoard, MoreAnchorsOfTheContract) { test::CheckAnchors(BoardKind::kImproved); }

TEST(SystemcImprovedBoard, BruteForceWhateverIsAskedAndTheTableKept) {
  test::CheckBruteForceAndTable(BoardKind::kImproved);
}

TEST(SystemcImprovedBoard, SameFiguresForTheSameRenderLaterInTheProcess) {
  test::CheckRepeatable(BoardKind::kImproved);
}

TEST(SystemcImprovedBoard, RandomScenesMatchSoftware) {
  test::CheckRandomScenes(BoardKind::kImproved, 7, 6, 9);
}

// 199 x 201 rays exceed bank B's 32K pixels: two passes (164 and 37 rows),
// each read back in one burst; the second has an odd voxel total (37 * 199
// rays of 3 samples), so its last voxel goes alone.
TEST(SystemcImprovedBoard, ImageOfTwoPassesMatchesSoftware) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 201, 201, 3, 12);
  const MapTable map = test::RandomMap(rng, 12);
  RenderParams p;
  p.dir = ParseDirection("-z", "dir");
  p.bbox.lo = {1, 0, 0};
  p.bbox.hi = {200, 201, 3};
  SystemcOptions o;
  o.board = BoardKind::kImproved;
  const RenderResult a = MakeSystemcRenderer(o)->Render(vol, map, p);
  const RenderResult b = MakeSoftwareRenderer()->Render(vol, map, p);
  EXPECT_EQ(test::FirstDifference(a.accum, b.accum), "");
}

TEST(SystemcImprovedBoard, PaperSphereBitExactAndFaster) {
  const Volume vol = GenerateSphere(SphereOptions{});
  const MapTable map = PresetMap("gray", 16);
  SystemcOptions o;
  o.board = BoardKind::kImproved;
  for (const char* dir : {"+x", "-z"}) {
    RenderParams p;
    p.dir = ParseDirection(dir, "dir");
    const std::clock_t c0 = std::clock();
    const RenderResult r = MakeSystemcRenderer(o)->Render(vol, map, p);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const RenderResult s = MakeSoftwareRenderer()->Render(vol, map, p);
    EXPECT_EQ(test::FirstDifference(r.accum, s.accum), "") << dir;
    std::printf("improved board, 128^3 sphere %s: modeled %.4f s (paper board %.2f s); "
                "simulated in %.3f s wall (%.2f M samples/s), %.3f s CPU (%.2f M "
                "samples/s)\n",
                dir, r.stats.modeled_seconds,
                BusTiming::Paper1998().PaperRenderSeconds(128, 12, dir[1] != 'x'),
                r.stats.seconds, r.stats.samples_visited / r.stats.seconds / 1e6, cpu,
                r.stats.samples_visited / cpu / 1e6);
    // Two voxels a bus word, an image of two words a pixel read in bursts.
    EXPECT_EQ(r.stats.bus_reads, 2u * 128 * 128);
    EXPECT_LT(r.stats.bus_writes, 128u * 128 * 128 / 2 + 16);
    // The board needs two clocks a sample at 33 MHz: about 0.126 s at least.
    EXPECT_GT(r.stats.modeled_seconds, 2.0 * 128 * 128 * 128 / (100e6 / 3));
    EXPECT_LT(r.stats.modeled_seconds, BusTiming::kTable1FastSeconds / 4);
  }
}

}  // namespace
}  // namespace vrc::host
