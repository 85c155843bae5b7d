// SPDX-License-Identifier: MIT
// `vrc render` end to end: what it writes, and what it refuses.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "host/io/image.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/core/volume.h"
#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"

namespace vrc::test {
namespace {

class CliRender : public ::testing::Test {
 public:  // also for the free helpers below
  void SetUp() override {
    std::mt19937 rng(Seed());
    vol_ = RandomVolume(rng, 12, 10, 8, 8);
    map_ = RandomMap(rng, 8);
    host::SaveVdt(vol_, dir_.File("v.vdt"));
    host::SaveVmt(map_, dir_.File("m.vmt"));
    host::SaveVmt(host::MapTable(9), dir_.File("m9.vmt"));
  }
  std::string Render(const std::string& extra) {
    return "render " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") + " " + extra;
  }
  // The command fails with one line naming `needle` and writes no file.
  void ExpectRefused(const std::string& args, const std::string& needle) {
    const int before = CountFiles(dir_.path());
    const CliResult r = RunVrc(args + " -o " + dir_.File("out.png") + " --accum-out " +
                                   dir_.File("out.raw"),
                               dir_.path());
    EXPECT_NE(r.code, 0) << args;
    EXPECT_TRUE(r.OneLineError()) << args << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(CountFiles(dir_.path()), before) << args;
  }
  TempDir dir_;
  host::Volume vol_;
  host::MapTable map_;
};

TEST_F(CliRender, AccumOutIsTheEngineResult) {
  const CliResult r = RunVrc(Render("--bits 10 --rounding nearest --dir -y --json --accum-out " +
                                    dir_.File("a.raw") + " -o " + dir_.File("a.png")),
                             dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["engine"], "software");
  EXPECT_EQ(j["bits"], 10);
  EXPECT_EQ(j["rounding"], "nearest");
  EXPECT_EQ(j["dir"], "-y");
  EXPECT_EQ(j["samples_total"], 12 * 10 * 8);
  EXPECT_TRUE(j.contains("seconds"));
  host::RenderParams p;
  p.dir = host::Direction{1, true};
  p.datapath = {10, host::Rounding::kNearest};
  const host::RenderResult want = host::MakeSoftwareRenderer()->Render(vol_, map_, p);
  std::ifstream in(dir_.File("a.raw"), std::ios::binary);
  std::vector<uint16_t> got(want.accum.data.size());
  in.read(reinterpret_cast<char*>(got.data()), static_cast<std::streamsize>(got.size() * 2));
  ASSERT_EQ(in.gcount(), static_cast<std::streamsize>(got.size() * 2));
  EXPECT_EQ(got, want.accum.data);
  EXPECT_GT(std::filesystem::file_size(dir_.File("a.png")), 0u);
}

TEST_F(CliRender, MaximumQualityHasNoRtl) {
  ExpectRefused(Render("--quality maximum --engine rtl"), "rtl");
}

TEST_F(CliRender, BadOptionsAreRefusedWithoutOutput) {
  ExpectRefused(Render("--bits 17"), "--bits 17");
  ExpectRefused(Render("--bits 7"), "--bits 7");
  ExpectRefused(Render("--dir +w"), "--dir");
  ExpectRefused(Render("--bbox 0:13,0:10,0:8"), "--bbox");
  ExpectRefused(Render("--bbox 3:3,0:10,0:8"), "--bbox");
  ExpectRefused(Render("--rounding up"), "--rounding");
  ExpectRefused(Render("--quality best"), "--quality");
  ExpectRefused(Render("--engine gpu"), "--engine");
  ExpectRefused(Render("--quality standard --bits 9"), "--bits 9");
  ExpectRefused("render " + dir_.File("v.vdt") + " --map " + dir_.File("m9.vmt"), "bits");
  ExpectRefused("render " + dir_.File("nope.vdt") + " --map " + dir_.File("m.vmt"), "nope.vdt");
}

TEST_F(CliRender, TruncatedFilesAreRefused) {
  std::filesystem::copy_file(dir_.File("v.vdt"), dir_.File("t.vdt"));
  std::filesystem::resize_file(dir_.File("t.vdt"), 300);
  ExpectRefused("render " + dir_.File("t.vdt") + " --map " + dir_.File("m.vmt"), "t.vdt");
  std::filesystem::copy_file(dir_.File("m.vmt"), dir_.File("t.vmt"));
  std::filesystem::resize_file(dir_.File("t.vmt"), 100);
  ExpectRefused("render " + dir_.File("v.vdt") + " --map " + dir_.File("t.vmt"), "t.vmt");
  ExpectRefused("render " + dir_.File("m.vmt") + " --map " + dir_.File("m.vmt"), "m.vmt");
}

// The paper's Hardware menu: no model of the width, so software with a notice;
// --strict refuses instead. VRC_RTL_WIDTHS hides the built models.
TEST_F(CliRender, RtlFallsBackToSoftwareUnlessStrict) {
  const std::string acc = dir_.File("fb.raw");
  ::setenv("VRC_RTL_WIDTHS", "8,16", 1);
  const CliResult r =
      RunVrc(Render("--engine rtl --bits 12 --json --accum-out " + acc), dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("notice"), std::string::npos) << r.err;
  EXPECT_TRUE(r.OneLineError()) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["engine"], "software");
  const CliResult strict = RunVrc(
      Render("--engine rtl --bits 12 --strict -o " + dir_.File("strict.png")), dir_.path());
  ::unsetenv("VRC_RTL_WIDTHS");
  EXPECT_NE(strict.code, 0);
  EXPECT_TRUE(strict.OneLineError()) << strict.err;
  EXPECT_NE(strict.err.find("--strict"), std::string::npos) << strict.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("strict.png")));
  // With the model there, the same command really runs the RTL engine.
  const CliResult rtl = RunVrc(Render("--engine rtl --bits 12 --strict --json"), dir_.path());
  ASSERT_EQ(rtl.code, 0) << rtl.err;
  const auto j = nlohmann::json::parse(rtl.out);
  EXPECT_EQ(j["engine"], "rtl");
  EXPECT_GT(j["bus_writes"].get<uint64_t>(), 0u);
}

// The picture of `--finish f` against the contract's formulas applied by
// hand to the same render's exact accumulators (--accum-out): with
// c = C / (255 ONE / 128), o = A / ONE and the background bg,
// over: c + (1 - o) bg; paper: c / o (bg where o = 0).
void ExpectFinishByHand(CliRender& t, const std::string& f) {
  const std::string img_path = t.dir_.File(f + ".tif"), acc_path = t.dir_.File(f + ".raw");
  const CliResult r = RunVrc(t.Render("--bits 12 --scale 1 --finish " + f +
                                      " --background 10,200,30 -o " +
                                      img_path + " --accum-out " + acc_path),
                             t.dir_.path());
  ASSERT_EQ(r.code, 0) << f << ": " << r.err;
  const host::RgbImage img = host::ReadImage(img_path);
  ASSERT_EQ(img.width, 12u);
  ASSERT_EQ(img.height, 10u);
  std::vector<uint16_t> acc(12 * 10 * 4);
  std::ifstream in(acc_path, std::ios::binary);
  in.read(reinterpret_cast<char*>(acc.data()), static_cast<std::streamsize>(acc.size() * 2));
  ASSERT_EQ(in.gcount(), static_cast<std::streamsize>(acc.size() * 2));
  const double one = 2048, full = 255.0 * 2048 / 128, bg[3] = {10 / 255.0, 200 / 255.0, 30 / 255.0};
  int partial = 0;
  for (size_t p = 0; p < 12 * 10; ++p) {
    const double o = acc[p * 4 + 3] / one;
    partial += o > 0 && o < 1;
    for (int ch = 0; ch < 3; ++ch) {
      const double c = acc[p * 4 + ch] / full;
      double want = f == "over" ? c + (1 - o) * bg[ch] : (o == 0 ? bg[ch] : c / o);
      want = want < 0 ? 0 : want > 1 ? 1 : want;
      ASSERT_NEAR(img.data[p * 3 + ch], want, 0.6 / 255)
          << f << " pixel " << p << " channel " << ch << " (C " << acc[p * 4 + ch] << ", A "
          << acc[p * 4 + 3] << ")";
    }
  }
  // The random scene has translucent pixels, where the two finishes differ.
  EXPECT_GT(partial, 0) << f;
}

// Without --scale or --size the picture's longer side is at least 512: the
// 12 x 10 render at the least whole factor that does it (43: 516 x 430),
// every ray a 43 x 43 block of its own colour with the nearest filter;
// --size gives the longer side exactly; the accumulators stay a pixel a ray.
TEST_F(CliRender, DefaultPictureIsAtLeast512AndSizeSetsItsLongerSide) {
  const std::string one = dir_.File("one.png"), big = dir_.File("big.png");
  ASSERT_EQ(RunVrc(Render("--scale 1 -o " + one), dir_.path()).code, 0);
  const CliResult r = RunVrc(Render("--json -o " + big + " --accum-out " + dir_.File("a.raw")),
                             dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["image"], (std::vector<uint32_t>{516, 430}));
  EXPECT_EQ(std::filesystem::file_size(dir_.File("a.raw")), 12u * 10 * 8);
  const host::RgbImage a = host::ReadImage(one), b = host::ReadImage(big);
  ASSERT_EQ(a.width, 12u);
  ASSERT_EQ(a.height, 10u);
  ASSERT_EQ(b.width, 516u);
  ASSERT_EQ(b.height, 430u);
  int colours = 0;
  for (uint32_t y = 0; y < b.height; ++y) {
    for (uint32_t x = 0; x < b.width; ++x) {
      const size_t i = (size_t{y} * b.width + x) * 3, k = (size_t{y / 43} * 12 + x / 43) * 3;
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(b.data[i + c], a.data[k + c]) << x << "," << y << " channel " << c;
      }
      colours += x % 43 == 0 && y % 43 == 0 && k > 0 && a.data[k] != a.data[k - 3];
    }
  }
  EXPECT_GT(colours, 10) << "the random scene's rays differ";
  // --size: the longer side, the other in proportion; with either filter.
  for (const char* filter : {"nearest", "bilinear"}) {
    const CliResult s = RunVrc(Render(std::string("--size 600 --json --filter ") + filter +
                                      " -o " + dir_.File("s.png")),
                               dir_.path());
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_EQ(nlohmann::json::parse(s.out)["image"], (std::vector<uint32_t>{600, 500})) << filter;
  }
  // A render 512 or more a side already stays a pixel a ray.
  std::mt19937 rng(Seed());
  host::SaveVdt(RandomVolume(rng, 520, 3, 2, 8), dir_.File("w.vdt"));
  const CliResult w = RunVrc("render " + dir_.File("w.vdt") + " --map " + dir_.File("m.vmt") +
                                 " --json -o " + dir_.File("w.png"),
                             dir_.path());
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_EQ(nlohmann::json::parse(w.out)["image"], (std::vector<uint32_t>{520, 3}));
}

TEST_F(CliRender, DisplayOptionsShapeThePicture) {
  // Scale 3 triples both sides; the corner beyond a far-off centre is background.
  ASSERT_EQ(RunVrc(Render("--dir +z --scale 3 --filter bilinear --center 100,100 "
                          "--background 10,200,30 -o " + dir_.File("s.png")),
                   dir_.path()).code, 0);
  const host::RgbImage img = host::ReadImage(dir_.File("s.png"));
  EXPECT_EQ(img.width, 36u);
  EXPECT_EQ(img.height, 30u);
  EXPECT_NEAR(img.data[0] * 255, 10, 0.6);
  EXPECT_NEAR(img.data[1] * 255, 200, 0.6);
  EXPECT_NEAR(img.data[2] * 255, 30, 0.6);
  for (const char* f : {"over", "paper"}) ExpectFinishByHand(*this, f);
  ASSERT_EQ(RunVrc(Render("--scale 1 -o " + dir_.File("e.exr")), dir_.path()).code, 0);
  EXPECT_EQ(host::ReadImage(dir_.File("e.exr")).width, 12u);
  ExpectRefused(Render("--scale 0"), "--scale");
  ExpectRefused(Render("--size 0"), "--size 0");
  ExpectRefused(Render("--size 16385"), "--size 16385");
  ExpectRefused(Render("--size 600 --scale 2"), "not with --scale");
  ExpectRefused(Render("--background 1,2"), "--background");
  ExpectRefused(Render("--finish matte"), "--finish");
  ExpectRefused(Render("--filter cubic"), "--filter");
}

}  // namespace
}  // namespace vrc::test

namespace vrc::test {
namespace {

// The ray-casting core on both hardware engines (issue 29): the raw
// accumulators of --view 30,20 are the software engine's; --json has the
// frame's bus traffic, the upload apart, and on the SystemC board the
// frame's modelled time and clock; a --dir render gives the software --dir
// render's accumulators, with a --bbox too (and MIP's values); a box outside
// the volume is refused in one line before anything is written.
TEST_F(CliRender, TheRaycastCoreOnBothHardwareEngines) {
  const auto raw = [&](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
  };
  ASSERT_EQ(RunVrc(Render("--bits 8 --view 30,20 --accum-out " + dir_.File("sw.raw") + " -o " +
                          dir_.File("sw.png")),
                   dir_.path())
                .code,
            0);
  ASSERT_EQ(RunVrc(Render("--bits 8 --dir -x --accum-out " + dir_.File("sw_dir.raw") + " -o " +
                          dir_.File("sw_dir.png")),
                   dir_.path())
                .code,
            0);
  for (const std::string engine : {"rtl", "systemc"}) {
    const CliResult r = RunVrc(Render("--bits 8 --engine " + engine +
                                      " --core raycast --view 30,20 --json --accum-out " +
                                      dir_.File(engine + ".raw") + " -o " +
                                      dir_.File(engine + ".png")),
                               dir_.path());
    if (r.code == 1 && r.err.find("no ") != std::string::npos) {
      GTEST_SKIP() << "no 8-bit ray-casting model: " << r.err;
    }
    ASSERT_EQ(r.code, 0) << engine << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["engine"], engine);
    EXPECT_EQ(j["core"], "raycast");
    const uint64_t pixels = j["width"].get<uint64_t>() * j["height"].get<uint64_t>();
    EXPECT_EQ(j["bus_reads"], 2 * pixels + 2) << engine;  // WAIT, SAMPLES, the image
    EXPECT_EQ(j["bus_bytes"],
              4 * (j["bus_writes"].get<uint64_t>() + j["bus_reads"].get<uint64_t>()));
    EXPECT_GT(j["upload_writes"].get<uint64_t>(), vol_.size() / 2) << "the volume went up";
    EXPECT_GT(j["cycles"].get<uint64_t>(), 0u);
    if (engine == "systemc") {
      EXPECT_EQ(j["board"], "raycast");
      const double clock = j["board_clock_hz"].get<double>();
      EXPECT_GT(clock, 1e6);
      EXPECT_GE(j["modeled_seconds"].get<double>(), j["cycles"].get<double>() / clock);
      EXPECT_GT(j["upload_modeled_seconds"].get<double>(), 0);
    }
    EXPECT_EQ(raw(dir_.File(engine + ".raw")), raw(dir_.File("sw.raw"))) << engine;
    // --dir: the view of its axis basis, the software --dir render's integers.
    const CliResult d = RunVrc(Render("--bits 8 --engine " + engine +
                                      " --core raycast --dir -x --accum-out " +
                                      dir_.File(engine + "_dir.raw") + " -o " +
                                      dir_.File(engine + "_dir.png")),
                               dir_.path());
    ASSERT_EQ(d.code, 0) << engine << ": " << d.err;
    EXPECT_EQ(raw(dir_.File(engine + "_dir.raw")), raw(dir_.File("sw_dir.raw"))) << engine;
    // --dir with a --bbox: the view of the box placed in the whole face,
    // the software --dir render's integers and MIP values (the boxes off
    // the faces, touching them, a voxel thick).
    for (const std::string box : {"--dir +x --bbox 2:9,1:10,0:5",
                                  "--dir -y --bbox 0:12,3:4,2:8 --mode mip --values-out",
                                  "--dir -z --bbox 5:6,0:10,7:8", "--dir +y --bbox 3:11,1:7,1:6"}) {
      const bool values = box.find("--values-out") != std::string::npos;
      const auto run = [&](const std::string& eng, const std::string& stem) {
        const std::string out = values ? " " + dir_.File(stem + "_val.raw") : "";
        return RunVrc(Render("--bits 8 " + eng + box + out + " --json --accum-out " +
                             dir_.File(stem + ".raw") + " -o " + dir_.File(stem + ".png")),
                      dir_.path());
      };
      const CliResult s = run("", "sw_box");
      ASSERT_EQ(s.code, 0) << box << ": " << s.err;
      const CliResult h = run("--engine " + engine + " --core raycast ", engine + "_box");
      ASSERT_EQ(h.code, 0) << engine << " " << box << ": " << h.err;
      const auto js = nlohmann::json::parse(s.out), jh = nlohmann::json::parse(h.out);
      for (const char* key : {"dir", "bbox", "width", "height", "samples_total"}) {
        EXPECT_EQ(jh[key], js[key]) << engine << " " << box << ": " << key;
      }
      const std::vector<char> got = raw(dir_.File(engine + "_box.raw"));
      EXPECT_EQ(got.size(), 8 * js["width"].get<size_t>() * js["height"].get<size_t>()) << box;
      EXPECT_EQ(got, raw(dir_.File("sw_box.raw"))) << engine << " " << box;
      if (values) {
        EXPECT_FALSE(raw(dir_.File(engine + "_box_val.raw")).empty());
        EXPECT_EQ(raw(dir_.File(engine + "_box_val.raw")), raw(dir_.File("sw_box_val.raw"))) << box;
      }
    }
    // A box the volume does not hold: refused as on every engine.
    ExpectRefused(
        Render("--bits 8 --engine " + engine + " --core raycast --dir +x --bbox 0:13,0:2,0:2"),
        "--bbox");
  }
}

}  // namespace
}  // namespace vrc::test
