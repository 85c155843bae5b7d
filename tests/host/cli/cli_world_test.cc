// SPDX-License-Identifier: MIT
// World-space views end to end (docs/DATAPATH.md "World-space views"): `vrc render
// --view` honours the spacing (the JSON's integers and image against the
// library's, accumulators against the engine's), the rtl and systemc engines
// stay bit-exact at a spacing-true view, named views against the turned
// --dir pictures, orbit upright about up, and bad input refused in one line,
// exit 2, nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/core/map_table.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/core/volume.h"
#include "host/engines/renderer.h"
#include "host/io/image.h"
#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"

namespace vrc::test {
namespace {

class CliWorld : public ::testing::Test {
 public:
  void SetUp() override {
    std::mt19937 rng(Seed());
    vol_ = RandomVolume(rng, 12, 10, 7, 8);
    vol_.spacing = {1, 1, 2};
    map_ = RandomMap(rng, 8);
    host::SaveVdt(vol_, dir_.File("v.vdt"));
    host::SaveVmt(map_, dir_.File("m.vmt"));
    // An RAS volume, spacing 1: superior slab bright, a marker on the
    // patient's right low down.
    host::Volume ras(8, 6, 5, 8);
    ras.orientation.known = true;
    for (uint32_t z = 0; z < 5; ++z)
      for (uint32_t y = 0; y < 6; ++y)
        for (uint32_t x = 0; x < 8; ++x)
          ras.at(x, y, z) = z >= 4 ? 250 : (x >= 6 && z <= 1 ? 150 : (y + x) % 3 * 20);
    host::SaveVdt(ras, dir_.File("ras.vdt"));
  }
  std::string Render(const std::string& file, const std::string& extra) {
    return "render " + dir_.File(file) + " --map " + dir_.File("m.vmt") + " " + extra;
  }
  std::vector<uint16_t> ReadRaw(const std::string& name, size_t n) {
    std::ifstream in(dir_.File(name), std::ios::binary);
    std::vector<uint16_t> got(n);
    in.read(reinterpret_cast<char*>(got.data()), static_cast<std::streamsize>(n * 2));
    EXPECT_EQ(in.gcount(), static_cast<std::streamsize>(n * 2)) << name;
    return got;
  }
  // vrc compare of v.vdt through m.vmt on `engine` at `view`: its --json,
  // checked to say every pixel (more than 100) identical.
  nlohmann::json CompareIdentical(const std::string& engine, const std::string& view) {
    const CliResult r = RunVrc("compare " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") +
                                   " --engine " + engine + " " + view + " --json",
                               dir_.path());
    EXPECT_EQ(r.code, 0) << engine << " " << view << ": " << r.out << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["identical"], true) << j.dump();
    EXPECT_GT(j["pixels"].get<int>(), 100) << j.dump();
    return j;
  }
  void ExpectUsage(const std::string& args, const std::string& needle) {
    const int before = CountFiles(dir_.path());
    const CliResult r = RunVrc(args + " -o " + dir_.File("out.png") + " --accum-out " +
                                   dir_.File("out.raw"),
                               dir_.path());
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_TRUE(r.OneLineError()) << args << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(CountFiles(dir_.path()), before) << args;
  }
  TempDir dir_;
  host::Volume vol_;
  host::MapTable map_;
};

TEST_F(CliWorld, ViewHonoursTheSpacing) {
  const CliResult r =
      RunVrc(Render("v.vdt", "--view 30,20 --json --accum-out " + dir_.File("a.raw")), dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // docs/DATAPATH.md "World-space views" 4.
  EXPECT_EQ(j["basis"]["u"], (std::vector<int>{56756, 0, -16384}));
  EXPECT_EQ(j["basis"]["d"], (std::vector<int>{43403, -31595, 37588}));
  EXPECT_EQ(j["extent"]["v"], (std::vector<int>{11207, 61584, 38823}));
  const host::ViewBasis b =
      host::VoxelBasis(host::FrameFromAngles(30, 20, {0, -1, 0}), {1, 1, 2}, true);
  host::RenderParams p;
  p.view = b;
  const host::ViewGeometry geo(vol_, b, host::BBox::Whole(vol_));
  EXPECT_EQ(j["width"], geo.width());
  EXPECT_EQ(j["height"], geo.height());
  const host::RenderResult want = host::MakeSoftwareRenderer()->Render(vol_, map_, p);
  EXPECT_EQ(ReadRaw("a.raw", want.accum.data.size()), want.accum.data);

  // 0,90: rows along z every half voxel (2 (7 - 1) + 1 = 13), or 7 in
  // voxel space; --spacing replaces the file's.
  auto size = [&](const std::string& extra) {
    const CliResult s = RunVrc(Render("v.vdt", "--view 0,90 --json " + extra), dir_.path());
    EXPECT_EQ(s.code, 0) << s.err;
    const auto k = nlohmann::json::parse(s.out);
    return std::vector<int>{k["width"].get<int>(), k["height"].get<int>()};
  };
  EXPECT_EQ(size(""), (std::vector<int>{12, 13}));
  EXPECT_EQ(size("--no-aspect"), (std::vector<int>{12, 7}));
  EXPECT_EQ(size("--spacing 1,1,1"), (std::vector<int>{12, 7}));
  EXPECT_EQ(size("--spacing 2,2,1"), (std::vector<int>{23, 7}));
  // --view 0,0 stays --dir +z at any spacing.
  ASSERT_EQ(RunVrc(Render("v.vdt", "--view 0,0 --accum-out " + dir_.File("v0.raw")), dir_.path()).code, 0);
  ASSERT_EQ(RunVrc(Render("v.vdt", "--dir +z --accum-out " + dir_.File("z.raw")), dir_.path()).code, 0);
  EXPECT_EQ(ReadRaw("v0.raw", 12 * 10 * 4), ReadRaw("z.raw", 12 * 10 * 4));
}

TEST_F(CliWorld, EnginesStayBitExactAtASpacingTrueView) {
  for (const char* engine : {"rtl", "rtl --core interleaved", "systemc"}) {
    for (const char* view : {"--view 30,20", "--view -60,45 --up 0.3,0,1", "--view 0,90"}) {
      const nlohmann::json j = CompareIdentical(engine, view);
      // The world view's integers, not the voxel-space ones (-32768).
      if (std::string(view) == "--view 30,20") {
        EXPECT_EQ(j["cases"][0]["basis"], "56756,0,-16384,11207,61584,9706,43403,-31595,37588");
      }
    }
  }
}

TEST_F(CliWorld, NamedViewsAreTheTurnedDirPictures) {
  const std::pair<const char*, const char*> pairs[] = {
      {"-y", "anterior"}, {"+y", "posterior"}, {"-x", "right"},
      {"+x", "left"},     {"-z", "superior"},  {"+z", "inferior"}};
  for (const auto& [dir, name] : pairs) {
    const CliResult a = RunVrc(Render("ras.vdt", std::string("--anatomical --dir ") + dir +
                                                     " -o " + dir_.File("d.png")),
                               dir_.path());
    ASSERT_EQ(a.code, 0) << a.err;
    const CliResult b = RunVrc(Render("ras.vdt", std::string("--anatomical --view ") + name +
                                                     " -o " + dir_.File("n.png")),
                               dir_.path());
    ASSERT_EQ(b.code, 0) << b.err;
    const host::RgbImage d = host::ReadImage(dir_.File("d.png"));
    const host::RgbImage n = host::ReadImage(dir_.File("n.png"));
    ASSERT_EQ(d.width, n.width) << name;
    ASSERT_EQ(d.height, n.height) << name;
    EXPECT_EQ(d.data, n.data) << name;
  }
  // The README's example: superior (the bright slab) at the top, the
  // patient's right (the marker) on the left, low down.
  // (The automatic gray map: brighter is a higher value.)
  ASSERT_EQ(RunVrc("render " + dir_.File("ras.vdt") + " --anatomical --dir -y --scale 1 -o " + dir_.File("f.png"),
                   dir_.path())
                .code,
            0);
  const host::RgbImage f = host::ReadImage(dir_.File("f.png"));
  ASSERT_EQ(f.width, 8u);
  ASSERT_EQ(f.height, 5u);
  auto px = [&](uint32_t x, uint32_t y) { return f.data[(uint64_t{y} * f.width + x) * 3]; };
  EXPECT_GT(px(3, 0), px(3, 4));  // top row the slab
  EXPECT_GT(px(0, 4), px(7, 4));  // the right-hand marker on the left
}

TEST_F(CliWorld, OrbitTurnsAboutUp) {
  auto frames = [&](const std::string& file, const std::string& extra) {
    const CliResult r = RunVrc("orbit " + dir_.File(file) + " --map " + dir_.File("m.vmt") +
                                   " --frames 5 --el 20 --json -o " + dir_.File("orb") + " " + extra,
                               dir_.path());
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out)["frames"];
  };
  // Up +z: every frame's U is horizontal (no z), its D at 20 degrees to it.
  for (const auto& f : frames("ras.vdt", "")) {
    EXPECT_EQ(f["basis"]["u"][2], 0) << f.dump();
    EXPECT_EQ(f["basis"]["d"][2], 22415) << f.dump();  // sin 20 * 65536
  }
  // An unoriented volume keeps the old orbit about y; --up +z turns it.
  for (const auto& f : frames("v.vdt", "--no-aspect")) EXPECT_EQ(f["basis"]["u"][1], 0);
  for (const auto& f : frames("v.vdt", "--up +z --no-aspect")) EXPECT_EQ(f["basis"]["u"][2], 0);
}

// docs/DATAPATH.md "A finer step": vrc render --step is the anchors' basis
// and the software engine on the step's map, every hardware engine gives
// the same accumulators, and bad steps are refused.
TEST_F(CliWorld, AFinerStepRendersAndStaysBitExact) {
  const CliResult r = RunVrc(
      Render("v.vdt", "--view 30,20 --spacing 1,1,1 --step 0.5 --json --accum-out " +
                          dir_.File("h.raw")),
      dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["basis"]["d"], (std::vector<int>{15396, -11207, 26667}));
  EXPECT_EQ(j["extent"]["d"], (std::vector<int>{61584, -44829, 106666}));
  host::Volume v = vol_;
  v.spacing = {1, 1, 1};
  host::RenderParams p;
  p.view = host::VoxelBasis(host::FrameFromAngles(30, 20, {0, -1, 0}), v.spacing, true,
                            "--view", 0.5);
  const host::RenderResult want =
      host::MakeSoftwareRenderer()->Render(v, host::StepOpacityMap(map_, 0.5), p);
  EXPECT_EQ(ReadRaw("h.raw", want.accum.data.size()), want.accum.data);
  // Twice the samples of step 1, about.
  const CliResult one =
      RunVrc(Render("v.vdt", "--view 30,20 --spacing 1,1,1 --json --no-skip"), dir_.path());
  const CliResult half =
      RunVrc(Render("v.vdt", "--view 30,20 --spacing 1,1,1 --step 0.5 --json --no-skip"), dir_.path());
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(half.code, 0) << half.err;
  const double ratio = nlohmann::json::parse(half.out)["samples_total"].get<double>() /
                       nlohmann::json::parse(one.out)["samples_total"].get<double>();
  EXPECT_NEAR(ratio, 2.0, 0.1);
  for (const char* engine : {"rtl --core raycast", "rtl --core improved", "systemc --core raycast"}) {
    for (const char* view : {"--view 30,20 --step 0.5", "--view -60,45 --step 0.25 --shade"}) {
      CompareIdentical(engine, view);
    }
  }
  // vrc analyze and vrc sheet take it too: another error figure, another
  // sheet; not without a view.
  const auto analyze = [&](const std::string& extra) {
    const CliResult a = RunVrc("analyze " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") +
                                   " --view 30,20 --min-bits 12 --max-bits 12 --json " + extra,
                               dir_.path());
    EXPECT_EQ(a.code, 0) << a.err;
    return a.out;
  };
  EXPECT_NE(analyze("--step 0.5"), analyze(""));
  const auto sheet = [&](const std::string& extra, const std::string& out) {
    const CliResult a = RunVrc("sheet " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") +
                                   " --qualities 8,maximum --view 30,20 -o " + dir_.File(out) + " " +
                                   extra,
                               dir_.path());
    EXPECT_EQ(a.code, 0) << a.err;
    std::ifstream in(dir_.File(out), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_NE(sheet("--step 0.5", "s05.png"), sheet("", "s1.png"));
  const CliResult nd = RunVrc("analyze " + dir_.File("v.vdt") + " --dir +x --step 0.5", dir_.path());
  EXPECT_EQ(nd.code, 2) << nd.err;
  EXPECT_NE(nd.err.find("--step 0.5: needs --view"), std::string::npos) << nd.err;
  ExpectUsage(Render("v.vdt", "--view 30,20 --step 0.01"), "--step 0.01: must be a number from 0.0625 to 1");
  ExpectUsage(Render("v.vdt", "--view 30,20 --step 2"), "--step 2: must be");
  ExpectUsage(Render("v.vdt", "--dir +x --step 0.5"), "--step 0.5: needs --view");
  ExpectUsage(Render("v.vdt", "--basis 65536,0,0,0,65536,0,0,0,65536 --step 0.5"),
              "--step 0.5: not with --basis");
  const CliResult o = RunVrc("orbit " + dir_.File("v.vdt") + " --step 0 -o " + dir_.File("orb"),
                             dir_.path());
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(o.OneLineError()) << o.err;
  EXPECT_NE(o.err.find("--step 0: must be"), std::string::npos) << o.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("orb")));
}

TEST_F(CliWorld, BadInputIsUsage) {
  ExpectUsage(Render("v.vdt", "--view 30,20 --spacing 0,1,1"), "--spacing '0,1,1'");
  ExpectUsage(Render("v.vdt", "--view 30,20 --spacing 1,-1,1"), "--spacing '1,-1,1'");
  ExpectUsage(Render("v.vdt", "--view 30,20 --spacing nan,1,1"), "--spacing 'nan,1,1'");
  ExpectUsage(Render("v.vdt", "--view 30,20 --up 0,0,0"), "--up '0,0,0'");
  ExpectUsage(Render("v.vdt", "--view 30,20 --up nan,0,1"), "--up 'nan,0,1'");
  ExpectUsage(Render("v.vdt", "--dir -z --up +z"), "--up (0,0,1): parallel");
  ExpectUsage(Render("v.vdt", "--view anterior"), "--view 'anterior': a named view needs --anatomical");
  ExpectUsage(Render("v.vdt", "--anatomical --view left"), "--view 'left'");
  ExpectUsage(Render("ras.vdt", "--anatomical --view left --up +z"), "--up '+z'");
  ExpectUsage(Render("v.vdt", "--basis 65536,0,0,0,65536,0,0,0,65536 --up +z"), "--up '+z'");
  const CliResult o = RunVrc("orbit " + dir_.File("v.vdt") + " --up 0,0,0 -o " + dir_.File("orb"),
                             dir_.path());
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(o.OneLineError()) << o.err;
  EXPECT_NE(o.err.find("--up '0,0,0'"), std::string::npos) << o.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("orb")));
}

}  // namespace
}  // namespace vrc::test
