// SPDX-License-Identifier: MIT
// `vrc compare`: the RTL engine against software, and the checker checked by
// faults injected into the RTL engine's accumulator registers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/core/geometry.h"
#include "host/core/view.h"
#include "host/core/volume.h"
#include "tests/host/cli/compare_util.h"
#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"
#include "tests/host/vcd_util.h"

namespace vrc {
namespace {

using test::AccumAfter;
using test::GtkwSignals;
using test::GtkwView;
using test::NumberAfter;
using test::ReadGtkwView;
using test::ReadText;

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // 16^3 blobs: 16 samples a ray along +z, 256 rays in raster order.
    ASSERT_EQ(Run("generate blobs --size 16 --voxel-bits 8 --seed 3 -o " + vol_).code, 0);
    ASSERT_EQ(Run("map preset gray --voxel-bits 8 -o " + map_).code, 0);
  }
  test::CliResult Run(const std::string& args) { return test::RunVrc(args, tmp_.path()); }
  std::string Base() const { return "compare " + vol_ + " --map " + map_; }

  test::TempDir tmp_;
  std::string vol_ = tmp_.File("b.vdt"), map_ = tmp_.File("g.vmt");
};

TEST_F(CompareCli, IdenticalWithoutAFaultInEveryDirection) {
  const test::CliResult r = Run(Base() + " --all-dirs --bits 9 --rounding nearest");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  // 6 faces of 16 x 16 rays.
  EXPECT_NE(r.out.find("identical: 1536 pixels in 6 directions"), std::string::npos)
      << r.out;
}

TEST_F(CompareCli, CatchesAFlippedOpacityBitAtItsPixelAndSample) {
  for (unsigned n : {1000u, 77u, 3001u}) {
    const test::CliResult r =
        Run(Base() + " --no-skip --inject-fault flip:a:2@" + std::to_string(n));
    ASSERT_EQ(r.code, 1) << n << ": " << r.out << r.err;
    // Brute force sends ray after ray in raster order, 16 samples each.
    const unsigned ray = n / 16, u = ray % 16, v = ray / 16, k = n % 16;
    const std::string pixel =
        "pixel (" + std::to_string(u) + ", " + std::to_string(v) + ")";
    EXPECT_NE(r.out.find("difference at " + pixel), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("struck at " + pixel + ", sample " + std::to_string(k)),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("first differing sample " + std::to_string(k) + " of 16"),
              std::string::npos)
        << r.out;
    // The rtl engine's A is 4 above the software's, unless it saturated on.
    EXPECT_NE(r.out.find("rtl      A"), std::string::npos) << r.out;
  }
}

TEST_F(CompareCli, CatchesAStuckColourBit) {
  const test::CliResult r = Run(Base() + " --bits 8 --inject-fault stuck1:r:0@100");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("first differing sample"), std::string::npos) << r.out;
}

TEST_F(CompareCli, RandomFaultIsReplayableFromItsSeed) {
  const test::CliResult a = Run(Base() + " --no-skip --inject-fault --seed 11");
  const test::CliResult b = Run(Base() + " --no-skip --inject-fault --seed 11");
  EXPECT_TRUE(a.code == 0 || a.code == 1) << a.out << a.err;
  EXPECT_NE(a.out.find("injecting fault "), std::string::npos) << a.out;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.code, b.code);
}

TEST_F(CompareCli, InputErrorsExitTwoWithOneLine) {
  for (const std::string& bad :
       {std::string(" --inject-fault flip:q:2@1"), std::string(" --inject-fault flip:a:12@1"),
        std::string(" --bits 17"), std::string(" --dir +w"),
        std::string(" --all-dirs --dir +x"), std::string(" --inject-fault bogus")}) {
    const test::CliResult r = Run(Base() + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out << r.err;
    EXPECT_TRUE(r.OneLineError()) << bad << ": " << r.err;
  }
  const test::CliResult r = Run("compare " + tmp_.File("missing.vdt") + " --map " + map_);
  EXPECT_EQ(r.code, 2) << r.err;
}

// The improved core's shading stage (--engine rtl --core improved): a flip
// of a' (ag: the opacity after the gradient-opacity factor) at sample n is
// caught at its pixel and sample, and the report names the sample's
// gradient indices and reflectance entry. The board sends whole rays in
// raster order, 16 samples each along +z.
TEST_F(CompareCli, CatchesAFaultInTheImprovedCoresShadingStage) {
  const std::string base = Base() + " --engine rtl --core improved --shade";
  const test::CliResult clean = Run(base);
  ASSERT_EQ(clean.code, 0) << clean.out << clean.err;
  EXPECT_NE(clean.out.find("identical: 256 pixels"), std::string::npos) << clean.out;
  int caught = 0;
  for (unsigned n : {1000u, 1500u, 2500u}) {
    const test::CliResult r = Run(base + " --inject-fault flip:ag:6@" + std::to_string(n));
    const unsigned ray = n / 16, u = ray % 16, v = ray / 16, k = n % 16;
    const std::string pixel = "pixel (" + std::to_string(u) + ", " + std::to_string(v) + ")";
    ASSERT_NE(r.out.find("struck at " + pixel + ", sample " + std::to_string(k)),
              std::string::npos)
        << n << ": " << r.out << r.err;
    if (r.code == 0) continue;  // an opaque ray hides the sample
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    ++caught;
    EXPECT_NE(r.out.find("difference at " + pixel), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("first differing sample " + std::to_string(k) + " of 16"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("direction index"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("magnitude index"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("reflectance (Fd, Fs)"), std::string::npos) << r.out;
  }
  EXPECT_GT(caught, 0);
}

TEST_F(CompareCli, StageFaultsNeedTheImprovedCoreAndFlipOnly) {
  for (const std::string& bad :
       {std::string(" --inject-fault flip:fd:1@0"),
        std::string(" --engine rtl --core interleaved --inject-fault flip:m:1@0"),
        std::string(" --engine rtl --core improved --shade --inject-fault stuck1:fs:1@0"),
        std::string(" --engine rtl --core improved --inject-fault flip:fx:1@0")}) {
    const test::CliResult r = Run(Base() + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out << r.err;
    EXPECT_TRUE(r.OneLineError()) << bad << ": " << r.err;
  }
}

TEST_F(CompareCli, TraceDirWritesTheRaysWaveformAndAMarkedSaveFile) {
  const std::string dir = tmp_.File("traces");
  std::filesystem::create_directory(dir);
  const test::CliResult r =
      Run(Base() + " --no-skip --inject-fault flip:a:2@1000 --trace-dir " + dir);
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  // Ray 62 in raster order: pixel (14, 3).
  EXPECT_TRUE(std::filesystem::file_size(dir + "/ray_14_3.fst") > 0);
  const std::string g = ReadText(dir + "/ray_14_3.gtkw");
  EXPECT_NE(g.find("[dumpfile] \"ray_14_3.fst\""), std::string::npos) << g;
  EXPECT_NE(g.find("u_opacity.acc_q[11:0]"), std::string::npos) << g;
  EXPECT_NE(g.find("-datapath"), std::string::npos) << g;
  EXPECT_EQ(g.find("\n*-4.500000 -1 "), std::string::npos) << "no marker set: " << g;
}

// The save file opens on the failing sample: the markers at its time in
// the trace, inside the window; the accumulators labelled A, R, G, B, each
// beside the software's value for the same sample, which the trace carries
// (the model's expect ports) and which at the marker are the report's
// software numbers while the registers hold the report's rtl ones; the
// entry split in hex; the fault port shown; the report's time in ns.
TEST_F(CompareCli, WaveformOpensOnTheFailingSampleBesideTheSoftwaresValues) {
  if (!test::HaveFst2vcd()) GTEST_SKIP() << "fst2vcd (Debian package gtkwave) is not installed";
  const std::string dir = tmp_.File("traces");
  for (const std::string fault : {"flip:a:2@1000", "flip:r:4@77"}) {
    std::filesystem::remove_all(dir);
    const test::CliResult r =
        Run(Base() + " --no-skip --inject-fault " + fault + " --trace-dir " + dir);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    // "t = 262294 ns in its waveform (cycle 131147 x 2 ns)".
    const long long t = NumberAfter(r.out, " t = ");
    const long long cycle = NumberAfter(r.out, "waveform (cycle ");
    ASSERT_GT(t, 0) << r.out;
    EXPECT_EQ(t, 2 * cycle) << r.out;
    EXPECT_NE(r.out.find(" ns in its waveform (cycle "), std::string::npos) << r.out;
    const std::vector<long long> rtl = AccumAfter(r.out, "    rtl      ");
    const std::vector<long long> sw = AccumAfter(r.out, "    software ");
    ASSERT_EQ(rtl.size(), 4u) << r.out;
    ASSERT_EQ(sw.size(), 4u) << r.out;
    ASSERT_NE(rtl, sw) << r.out;
    const size_t ray = r.out.find("waveform " + dir + "/");
    ASSERT_NE(ray, std::string::npos) << r.out;
    const std::string fst = r.out.substr(ray + 9, r.out.find(".fst", ray) + 4 - ray - 9);
    const std::string gtkw = fst.substr(0, fst.size() - 4) + ".gtkw";
    const std::string g = ReadText(gtkw);

    // The markers on the sample; the window (GTKWave: 2^-zoom ns in 200
    // pixels; the wave area of the save file's 1400-pixel window, less its
    // 250-pixel signal list and a margin, 1100 pixels: 124 ns, of which
    // 117 showed under Xvfb) shows it, with a sample or more before it.
    const GtkwView view = ReadGtkwView(g);
    EXPECT_EQ(view.marker, t) << g;
    EXPECT_EQ(view.marker_a, t) << g;
    ASSERT_GE(view.start, 0) << g;
    const double window = 1100 * std::pow(2.0, -view.zoom) / 200;
    EXPECT_GE(t - view.start, 10) << g;
    EXPECT_LT(t - view.start, window - 16) << g;
    for (const std::string label :
         {"+{A} vrc.vrc_top.u_datapath.u_opacity.acc_q[11:0]",
          "+{R} vrc.vrc_top.u_datapath.u_red.acc_q[11:0]",
          "+{G} vrc.vrc_top.u_datapath.u_green.acc_q[11:0]",
          "+{B} vrc.vrc_top.u_datapath.u_blue.acc_q[11:0]", "+{A software} vrc.expect_a_i[11:0]",
          "+{B software} vrc.expect_b_i[11:0]", "vrc.expect_miss_o",
          "+{fault xor} vrc.fault_xor_i[47:0]", "+{fault set} vrc.fault_set_i[47:0]",
          "+{fault clr} vrc.fault_clr_i[47:0]"}) {
      EXPECT_NE(g.find(label + "\n"), std::string::npos) << label << "\n" << g;
    }
    // The entry and its four bytes in hex (@22), nothing in between
    // changing the flags.
    const size_t entry = g.find("@22\n+{entry} vrc.vrc_top.u_datapath.entry_i[31:0]\n");
    const size_t entry_b = g.find("+{entry b} vrc.vrc_top.u_datapath.u_blue.color_i[7:0]\n");
    ASSERT_NE(entry, std::string::npos) << g;
    ASSERT_NE(entry_b, std::string::npos) << g;
    EXPECT_EQ(g.substr(entry + 4, entry_b - entry - 4).find('@'), std::string::npos) << g;

    const test::Vcd vcd = test::Vcd::FromFst(fst);
    ASSERT_TRUE(vcd.ok()) << fst;
    EXPECT_EQ(vcd.timescale(), "1ns");
    // GTKWave opens at the dump's start instead when the window would run
    // past its end: the start leaves the 124 ns it reckons the window spans.
    ASSERT_FALSE(vcd.Changes("vrc.clk_i").empty());
    EXPECT_LE(view.start + 124, static_cast<long long>(vcd.Changes("vrc.clk_i").back().first))
        << g;
    // Every signal of the save file is in the trace.
    for (const std::string& sig : GtkwSignals(g)) EXPECT_TRUE(vcd.Has(sig)) << sig;
    const std::string dp = "vrc.vrc_top.u_datapath.";
    const char* regs[4] = {"u_opacity", "u_red", "u_green", "u_blue"};
    const char* expect[4] = {"vrc.expect_a_i", "vrc.expect_r_i", "vrc.expect_g_i",
                             "vrc.expect_b_i"};
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(vcd.At(dp + regs[i] + ".acc_q", t), rtl[i]) << fault << " " << regs[i];
      EXPECT_EQ(vcd.At(expect[i], t), sw[i]) << fault << " " << expect[i];
    }
    // The registers took the failing sample at the marker's edge: they
    // held something else just before it.
    bool changed = false;
    for (int i = 0; i < 4; ++i) {
      changed |= vcd.At(dp + regs[i] + ".acc_q", t - 1) != rtl[i];
    }
    EXPECT_TRUE(changed) << fault;
    // The difference line rises at the marker and not before: the software's
    // values sat beside the registers' sample for sample until then.
    EXPECT_EQ(vcd.At("vrc.expect_valid_i", t), 1);
    EXPECT_EQ(vcd.At("vrc.expect_miss_o", t), 1) << fault;
    EXPECT_EQ(vcd.At("vrc.expect_miss_o", t - 1), 0) << fault;
    for (const auto& [time, bits] : vcd.Changes("vrc.expect_miss_o")) {
      if (bits == "1") {
        EXPECT_EQ(time, static_cast<uint64_t>(t)) << fault;
        break;
      }
    }
  }
}

// On the improved core the save file names the improved core's signals
// (vrc_imp_top: it has no expect ports), every one of them in the trace;
// at the marker the accumulators hold the report's rtl values, and the
// sample the datapath took there is the report's: its direction index in
// the shading stage, its shaded entry on the datapath's input.
TEST_F(CompareCli, ImprovedCoresSaveFileNamesTheImprovedCoresSignals) {
  const std::string dir = tmp_.File("traces");
  // Sample 2500: ray 156, pixel (12, 9), its sample 4 (voxel 21, a gradient
  // (15, 24, -31), a shaded entry of 0x00040404).
  const test::CliResult r = Run(Base() + " --engine rtl --core improved --shade" +
                                " --inject-fault flip:a:2@2500 --trace-dir " + dir);
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  const size_t ray = r.out.find("waveform " + dir + "/");
  ASSERT_NE(ray, std::string::npos) << r.out;
  const std::string fst = r.out.substr(ray + 9, r.out.find(".fst", ray) + 4 - ray - 9);
  const std::string g = ReadText(fst.substr(0, fst.size() - 4) + ".gtkw");
  const std::string top = "vrc.vrc_imp_top.", dp = top + "u_datapath.", st = top + "u_stream.";
  for (const std::string& label :
       {"+{A} " + dp + "u_opacity.acc_q[11:0]", "+{B} " + dp + "u_blue.acc_q[11:0]",
        "+{shaded entry} " + dp + "entry_i[31:0]", "+{direction index} " + st + "dir_q[14:0]",
        "+{reflectance Fd:Fs read} " + st + "refl_cur[15:0]", "+{Fg} " + st + "fg_eff[7:0]",
        "+{m} " + st + "m_q[15:0]",
        std::string("+{fault xor a':R':Fd:Fs} vrc.fault_shade_xor_i[31:0]")}) {
    EXPECT_NE(g.find(label + "\n"), std::string::npos) << label << "\n" << g;
  }
  // No alias has braces of its own: GTKWave 3.3 drops such a trace.
  std::istringstream lines(g);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("+{", 0) != 0) continue;
    const std::string alias = line.substr(2, line.find("} ") - 2);
    EXPECT_EQ(alias.find_first_of("{}"), std::string::npos) << line;
  }
  // Nothing of the 1998 core's.
  EXPECT_EQ(g.find("vrc.vrc_top."), std::string::npos) << g;
  EXPECT_EQ(g.find("expect_"), std::string::npos) << g;
  const long long t = NumberAfter(r.out, " t = ");
  ASSERT_GT(t, 0) << r.out;
  EXPECT_EQ(ReadGtkwView(g).marker, t) << g;
  if (!test::HaveFst2vcd()) GTEST_SKIP() << "fst2vcd (Debian package gtkwave) is not installed";
  const test::Vcd vcd = test::Vcd::FromFst(fst);
  ASSERT_TRUE(vcd.ok()) << fst;
  for (const std::string& sig : GtkwSignals(g)) EXPECT_TRUE(vcd.Has(sig)) << sig;
  const std::vector<long long> rtl = AccumAfter(r.out, "    rtl      ");
  ASSERT_EQ(rtl.size(), 4u) << r.out;
  const char* regs[4] = {"u_opacity", "u_red", "u_green", "u_blue"};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(vcd.At(dp + regs[i] + ".acc_q", t), rtl[i]) << regs[i];
  const long long direction = NumberAfter(r.out, "direction index ");
  ASSERT_GE(direction, 0) << r.out;
  EXPECT_EQ(vcd.At(st + "dir_q", t - 1), direction) << r.out;
  const size_t entry = r.out.find("shaded entry 0x");
  ASSERT_NE(entry, std::string::npos) << r.out;
  EXPECT_EQ(vcd.At(dp + "entry_i", t - 1), std::stoll(r.out.substr(entry + 15, 8), nullptr, 16))
      << r.out;
}

TEST_F(CompareCli, TraceDirIsMadeWhenATraceIsWritten) {
  // Nested and missing: made on the difference.
  const std::string dir = tmp_.File("new/traces");
  test::CliResult r =
      Run(Base() + " --no-skip --inject-fault flip:a:2@1000 --trace-dir " + dir);
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(std::filesystem::file_size(dir + "/ray_14_3.fst") > 0);
  // No difference: nothing to trace, no folder.
  const std::string none = tmp_.File("unused");
  r = Run(Base() + " --trace-dir " + none);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_FALSE(std::filesystem::exists(none));
  // A file where the folder should be: refused before anything runs.
  const std::string file = tmp_.File("a_file");
  std::ofstream(file) << "x";
  r = Run(Base() + " --inject-fault flip:a:2@1000 --trace-dir " + file);
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.err, "vrc: --trace-dir " + file + ": exists and is not a directory\n");
}

TEST_F(CompareCli, RenderTraceWindowKeepsTheWaveformSmall) {
  const std::string full = tmp_.File("full.fst"), win = tmp_.File("win.fst");
  const std::string render = "render " + vol_ + " --map " + map_ + " --engine rtl --strict";
  ASSERT_EQ(Run(render + " --trace " + full).code, 0);
  const test::CliResult r = Run(render + " --trace " + win + " --trace-window 2:3,4:4");
  ASSERT_EQ(r.code, 0) << r.err;
  // 2 rays of 256: less than a fifth of the whole render's waveform.
  EXPECT_LT(std::filesystem::file_size(win) * 5, std::filesystem::file_size(full));
  const test::CliResult bad = Run(render + " --trace-window 2:3,4:4");
  EXPECT_NE(bad.code, 0);
  EXPECT_TRUE(bad.OneLineError()) << bad.err;
}

TEST_F(CompareCli, RenderWritesVcdThroughFst2vcd) {
  if (std::system("command -v fst2vcd >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "fst2vcd (Debian package gtkwave) is not installed";
  }
  const std::string vcd = tmp_.File("w.vcd");
  const test::CliResult r = Run("render " + vol_ + " --map " + map_ +
                                " --engine rtl --strict --trace " + vcd +
                                " --trace-window 0:0,0:0");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(vcd);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.rfind("$date", 0), 0u) << first;
  EXPECT_FALSE(std::filesystem::exists(vcd + ".tmp.fst"));
}

TEST_F(CompareCli, RenderWithAFaultDiffersFromWithout) {
  const std::string render =
      "render " + vol_ + " --map " + map_ + " --engine rtl --strict --no-skip --accum-out ";
  ASSERT_EQ(Run(render + tmp_.File("n.raw")).code, 0);
  ASSERT_EQ(Run(render + tmp_.File("f.raw") + " --inject-fault flip:a:2@1000").code, 0);
  std::ifstream n(tmp_.File("n.raw"), std::ios::binary), f(tmp_.File("f.raw"), std::ios::binary);
  const std::string a((std::istreambuf_iterator<char>(n)), {}),
      b((std::istreambuf_iterator<char>(f)), {});
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(a, b);
}

TEST_F(CompareCli, JunitHasATestcaseForEveryDirection) {
  const std::string xml = tmp_.File("report.xml");
  const test::CliResult r = Run(Base() + " --all-dirs --junit " + xml);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::ifstream in(xml);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string x = ss.str();
  EXPECT_EQ(x.rfind("<?xml version=\"1.0\"", 0), 0u) << x;
  EXPECT_NE(x.find("tests=\"6\" failures=\"0\""), std::string::npos) << x;
  for (const char* d : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
    EXPECT_NE(x.find(std::string("name=\"dir ") + d + ", B 12, trunc\""), std::string::npos)
        << d << ": " << x;
  }
  EXPECT_EQ(x.find("<failure"), std::string::npos) << x;
  EXPECT_EQ(test::CountFiles(tmp_.path()), 3) << "no temporary file left";
}

TEST_F(CompareCli, JunitFailureHasTheFirstMismatchAndTheWaveform) {
  const std::string dir = tmp_.File("traces"), xml = tmp_.File("report.xml");
  const test::CliResult r = Run(Base() + " --all-dirs --no-skip --inject-fault flip:a:2@1000 " +
                                "--trace-dir " + dir + " --junit " + xml);
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  std::ifstream in(xml);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string x = ss.str();
  // The fault strikes in the first direction only: one failure of six.
  EXPECT_NE(x.find("tests=\"6\" failures=\"1\""), std::string::npos) << x;
  EXPECT_NE(x.find("<failure type=\"mismatch\" message=\"vrc compare: difference at pixel ("),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("first differing sample"), std::string::npos) << x;
  const std::string key = "<property name=\"waveform\" value=\"";
  const size_t at = x.find(key);
  ASSERT_NE(at, std::string::npos) << x;
  const std::string fst = x.substr(at + key.size(), x.find('"', at + key.size()) - at - key.size());
  EXPECT_EQ(fst.rfind(dir + "/ray_", 0), 0u) << fst;
  EXPECT_TRUE(std::filesystem::file_size(fst) > 0) << fst;
}

TEST_F(CompareCli, JunitDashIsStandardOutputWithTheTextOnStderr) {
  const test::CliResult r = Run(Base() + " --junit -");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("<?xml", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("</testsuites>"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("identical"), std::string::npos) << r.err;
  const test::CliResult bad = Run(Base() + " --junit " + tmp_.File("no/such/r.xml"));
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_TRUE(bad.OneLineError()) << bad.err;
}

// compare at any view direction: a sphere at 30,20, every engine, a fault
// caught at its pixel and sample of the view, bad views refused.
class CompareView : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(Run("generate sphere --size 16 --voxel-bits 8 -o " + vol_).code, 0);
    ASSERT_EQ(Run("map preset gray --voxel-bits 8 -o " + map_).code, 0);
  }
  test::CliResult Run(const std::string& args) { return test::RunVrc(args, tmp_.path()); }
  std::string Base() const { return "compare " + vol_ + " --map " + map_; }

  test::TempDir tmp_;
  std::string vol_ = tmp_.File("s.vdt"), map_ = tmp_.File("g.vmt");
};

TEST_F(CompareView, SphereAt30_20IsIdenticalOnEveryEngine) {
  const host::Volume vol = host::LoadVdt(vol_);
  const host::ViewBasis b = host::BasisFromAngles(30, 20);
  const host::ViewGeometry geo(vol, b, host::BBox::Whole(vol));
  const std::string pixels = std::to_string(geo.pixels());
  for (const std::string& engine :
       {std::string(""), std::string(" --core interleaved"), std::string(" --engine systemc"),
        std::string(" --bits 10 --rounding nearest")}) {
    const test::CliResult r = Run(Base() + " --view 30,20 --json" + engine);
    ASSERT_EQ(r.code, 0) << engine << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("identical: " + pixels + " pixels in view 30,20"), std::string::npos)
        << engine << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["identical"], true);
    EXPECT_EQ(j["pixels"], geo.pixels());
    ASSERT_EQ(j["cases"].size(), 1u);
    EXPECT_TRUE(j["cases"][0]["dir"].is_null());
    EXPECT_EQ(j["cases"][0]["basis"], b.ToString()) << engine;
  }
  // The same view as nine integers.
  const test::CliResult r = Run(Base() + " --basis " + b.ToString());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("identical: " + pixels + " pixels in basis " + b.ToString()),
            std::string::npos)
      << r.out;
}

TEST_F(CompareView, CatchesAFaultAtItsPixelAndSampleOfTheView) {
  const host::Volume vol = host::LoadVdt(vol_);
  const host::ViewGeometry geo(vol, host::BasisFromAngles(30, 20), host::BBox::Whole(vol));
  for (const uint64_t n : std::vector<uint64_t>{100, 1234, geo.SamplesInside() - 3}) {
    // Brute force on one thread: the rays in raster order, each its inside
    // samples (ViewGeometry::RayRange).
    uint32_t u = 0, v = 0;
    int64_t k = -1;
    uint64_t before = 0;
    for (uint32_t j = 0; j < geo.height() && k < 0; ++j) {
      for (uint32_t i = 0; i < geo.width(); ++i) {
        int64_t k0 = 0, k1 = -1;
        if (!geo.RayRange(i, j, &k0, &k1)) continue;
        const uint64_t len = static_cast<uint64_t>(k1 - k0 + 1);
        if (n < before + len) {
          u = i, v = j, k = static_cast<int64_t>(n - before);
          break;
        }
        before += len;
      }
    }
    ASSERT_GE(k, 0) << n;
    const std::string xml = tmp_.File("r.xml");
    const test::CliResult r = Run(Base() + " --view 30,20 --no-skip --inject-fault flip:a:3@" +
                                  std::to_string(n) + " --junit " + xml);
    ASSERT_EQ(r.code, 1) << n << ": " << r.out << r.err;
    const std::string pixel = "pixel (" + std::to_string(u) + ", " + std::to_string(v) + ")";
    EXPECT_NE(r.out.find("difference at " + pixel + ", view 30,20"), std::string::npos)
        << n << ": " << r.out;
    EXPECT_NE(r.out.find("struck at " + pixel + ", sample " + std::to_string(k)),
              std::string::npos)
        << n << ": " << r.out;
    EXPECT_NE(r.out.find("first differing sample " + std::to_string(k) + " of "),
              std::string::npos)
        << n << ": " << r.out;
    std::ifstream in(xml);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NE(ss.str().find("<property name=\"basis\" value=\"" +
                            host::BasisFromAngles(30, 20).ToString() + "\"/>"),
              std::string::npos)
        << ss.str();
    EXPECT_NE(ss.str().find("name=\"view 30,20, B 12, trunc\""), std::string::npos) << ss.str();
  }
}

TEST_F(CompareView, BadViewsAreRefusedInOneLine) {
  for (const std::string& bad :
       {std::string(" --view 30"), std::string(" --view a,b"), std::string(" --view inf,0"),
        std::string(" --view 30,20 --dir +x"), std::string(" --view 30,20 --all-dirs"),
        std::string(" --view 30,20 --basis 65536,0,0,0,65536,0,0,0,65536"),
        std::string(" --basis 1,2,3"), std::string(" --basis 0,0,0,0,65536,0,0,0,65536"),
        std::string(" --view 30,20 --engine software"),
        std::string(" --view 30,20 --engine systemc --inject-fault flip:a:1@3"),
        std::string(" --view 30,20 --json --junit -")}) {
    const test::CliResult r = Run(Base() + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out << r.err;
    EXPECT_TRUE(r.OneLineError()) << bad << ": " << r.err;
    EXPECT_EQ(r.out, "") << bad;
  }
}

}  // namespace
}  // namespace vrc
