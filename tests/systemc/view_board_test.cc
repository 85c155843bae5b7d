// SPDX-License-Identifier: MIT
// Any view direction through the SystemC engine, both boards: the host's
// resampled samples go over the modeled bus as voxels (the improved board
// in bands of rays of one length), and the accumulators are the software
// engine's, integer for integer.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "host/core/error.h"

#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "host/engines/systemc/systemc_engine.h"
#include "tests/systemc/sc_test_util.h"

namespace vrc::host {
namespace {

void CheckViews(BoardKind board) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 10, 9, 8, 8);
  const MapTable map = test::RandomMap(rng, 8);
  SystemcOptions o;
  o.board = board;
  auto sc = MakeSystemcRenderer(o);
  const double angles[][2] = {{0, 0}, {30, 0}, {30, 20}, {45, 45}, {-100, 40}};
  for (int bits : SystemcWidths()) {
    for (const auto& an : angles) {
      for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
        for (bool with_box : {false, true}) {
          RenderParams p;
          p.view = BasisFromAngles(an[0], an[1]);
          p.datapath = {bits, rd};
          if (with_box) p.bbox = BBox{{1, 2, 1}, {9, 8, 6}};
          const RenderResult want = MakeSoftwareRenderer()->Render(vol, map, p);
          const RenderResult got = sc->Render(vol, map, p);
          EXPECT_EQ(test::FirstDifference(got.accum, want.accum), "")
              << BoardName(board) << " view " << an[0] << "," << an[1]
              << " bits " << bits << " " << RoundingName(rd) << " box "
              << with_box;
          EXPECT_EQ(got.stats.samples_visited, want.stats.samples_total);
          EXPECT_GT(got.stats.modeled_seconds, 0.0);
        }
      }
    }
  }
}

TEST(SystemcView, PaperBoardMatchesSoftware) { CheckViews(BoardKind::kPaper); }
TEST(SystemcView, ImprovedBoardMatchesSoftware) {
  CheckViews(BoardKind::kImproved);
}

// Issue 28's modes are not on the SystemC boards: refused as bad usage,
// naming the option, before the kernel runs.
TEST(SystemcView, ShadingAndMipAreRefused) {
  const Volume vol(4, 4, 4, 8);
  const MapTable map(8);
  for (BoardKind board : {BoardKind::kPaper, BoardKind::kImproved}) {
    SystemcOptions o;
    o.board = board;
    auto sc = MakeSystemcRenderer(o);
    RenderParams p;
    auto s = std::make_shared<ShadeSetup>();
    s->shade = true;
    p.shade = s;
    try {
      sc->Render(vol, map, p);
      ADD_FAILURE() << "shaded on " << BoardName(board);
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--shade"), std::string::npos) << e.what();
    }
    p.shade = nullptr;
    p.mode = RenderMode::kMip;
    try {
      sc->Render(vol, map, p);
      ADD_FAILURE() << "MIP on " << BoardName(board);
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--mode mip"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace vrc::host
