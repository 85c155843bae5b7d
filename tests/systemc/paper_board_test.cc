// SPDX-License-Identifier: MIT
// The 1998 board through the SystemC engine: bit-exact with the software
// engine, and the bus timing model reproduces the hardware column of the
// paper's Table 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>
#include <random>

#include "host/driver/bus_timing.h"
#include "host/io/generate.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/engines/systemc/systemc_engine.h"
#include "tests/systemc/sc_test_util.h"

namespace vrc::host {
namespace {

// The contract's anchors, literal numbers, not the software engine's.
TEST(SystemcPaperBoard, MoreAnchorsOfTheContract) { test::CheckAnchors(BoardKind::kPaper); }

TEST(SystemcPaperBoard, BruteForceWhateverIsAskedAndTheTableKept) {
  test::CheckBruteForceAndTable(BoardKind::kPaper);
}

TEST(SystemcPaperBoard, SameFiguresForTheSameRenderLaterInTheProcess) {
  test::CheckRepeatable(BoardKind::kPaper);
}

TEST(SystemcPaperBoard, RandomScenesMatchSoftware) {
  test::CheckRandomScenes(BoardKind::kPaper, 7, 6, 9);
}

// A render the calibration never saw: 48^3 voxels, B = 8 (one read a ray,
// not two), a strided view (-y). The transactions are counted by hand (a
// voxel write a sample, a clear a ray and the CTRL write, one packed read a
// ray), and the simulated time, charged transaction by transaction, must be
// the closed form's prediction for this size, width and view, which is not
// one of Table 1's two fitted times.
TEST(SystemcPaperBoard, TimingTheCalibrationDidNotFit) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 48, 48, 48, 8);
  const MapTable map = test::RandomMap(rng, 8);
  RenderParams p;
  p.dir = ParseDirection("-y", "dir");
  p.datapath.bits = 8;
  const RenderResult r = MakeSystemcRenderer()->Render(vol, map, p);
  EXPECT_EQ(r.stats.bus_writes, 48u * 48 * 48 + 48 * 48 + 1);
  EXPECT_EQ(r.stats.bus_reads, 48u * 48);
  const double predicted = BusTiming::Paper1998().PaperRenderSeconds(48, 8, true);
  std::printf("48^3, B = 8, -y: simulated %.5f s, closed form %.5f s (Table 1 fitted 128^3 "
              "at B = 12 only)\n", r.stats.modeled_seconds, predicted);
  EXPECT_NEAR(r.stats.modeled_seconds, predicted, predicted * 0.005);
}

class SystemcPaperSphere : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    vol_ = new Volume(GenerateSphere(SphereOptions{}));
    map_ = new MapTable(PresetMap("gray", 16));
  }
  static void TearDownTestSuite() {
    delete vol_;
    delete map_;
  }
  static RenderResult Render(const char* dir) {
    RenderParams p;
    p.dir = ParseDirection(dir, "dir");
    const std::clock_t c0 = std::clock();
    RenderResult r = MakeSystemcRenderer()->Render(*vol_, *map_, p);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("paper board, 128^3 sphere %s: modeled %.4f s; simulated in %.3f s wall "
                "(%.2f M samples/s), %.3f s CPU (%.2f M samples/s)\n",
                dir, r.stats.modeled_seconds, r.stats.seconds,
                r.stats.samples_visited / r.stats.seconds / 1e6, cpu,
                r.stats.samples_visited / cpu / 1e6);
    return r;
  }
  static Volume* vol_;
  static MapTable* map_;
};
Volume* SystemcPaperSphere::vol_ = nullptr;
MapTable* SystemcPaperSphere::map_ = nullptr;

// Table 1's fast figure (rays along x) and the closed form agree with the
// simulated transactions.
TEST_F(SystemcPaperSphere, BitExactAndTable1FastView) {
  const RenderResult r = Render("+x");
  RenderParams p;
  p.dir = ParseDirection("+x", "dir");
  const RenderResult s = MakeSoftwareRenderer()->Render(*vol_, *map_, p);
  EXPECT_EQ(test::FirstDifference(r.accum, s.accum), "");
  EXPECT_EQ(r.stats.samples_visited, 128u * 128 * 128);
  // One voxel write a sample, a clear a ray; two reads a ray at 12 bits.
  EXPECT_EQ(r.stats.bus_writes, 128u * 128 * 128 + 128 * 128 + 1);
  EXPECT_EQ(r.stats.bus_reads, 2u * 128 * 128);
  EXPECT_NEAR(r.stats.modeled_seconds, BusTiming::kTable1FastSeconds, 0.01);
  EXPECT_NEAR(r.stats.modeled_seconds,
              BusTiming::Paper1998().PaperRenderSeconds(128, 12, false), 0.005);
}

TEST_F(SystemcPaperSphere, Table1SlowView) {
  const RenderResult r = Render("-z");
  EXPECT_NEAR(r.stats.modeled_seconds, BusTiming::kTable1SlowSeconds, 0.01);
}

}  // namespace
}  // namespace vrc::host
