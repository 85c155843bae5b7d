// SPDX-License-Identifier: MIT
// `vrc compare` and `vrc regress` on the ray-casting core (--core raycast,
// issue 29): identical at views, widths, roundings, skipping on and off and
// termination; a fault in an accumulator or one of the core's registers
// (rtl/raycast/vrc_rc_fault.sv) caught and named to its pixel, sample and
// stage; the traced ray's FST and GTKWave save file; regress's sweep of the
// same and its coverage on the core's coverage model.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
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
using test::NumberAfter;
using test::ReadGtkwView;
using test::ReadText;

class CompareRc : public ::testing::Test {
 protected:
  void SetUp() override {
    // 16^3 blobs at 30,20: a 25 x 25 image or so, some 20 samples a ray.
    ASSERT_EQ(Run("generate blobs --size 16 --voxel-bits 8 --seed 3 -o " + vol_).code, 0);
    ASSERT_EQ(Run("map preset gray --voxel-bits 8 -o " + map_).code, 0);
  }
  test::CliResult Run(const std::string& args) { return test::RunVrc(args, tmp_.path()); }
  std::string Base() const {
    return "compare " + vol_ + " --map " + map_ + " --engine rtl --core raycast";
  }
  // Brute force, the rays in raster order, each its inside samples: the
  // pixel and ray sample of the frame's composited sample n.
  bool Locate(uint64_t n, uint32_t* u, uint32_t* v, int64_t* k) const {
    const host::Volume vol = host::LoadVdt(vol_);
    return Locate(host::ViewGeometry(vol, host::BasisFromAngles(30, 20), host::BBox::Whole(vol)),
                  n, u, v, k);
  }
  // The same in the view `geo`.
  static bool Locate(const host::ViewGeometry& geo, uint64_t n, uint32_t* u, uint32_t* v,
                     int64_t* k) {
    // The rays in the core's order (docs/RAYCAST.md: strips of two columns
    // from the left, each top to bottom, left to right in a row).
    uint64_t before = 0;
    std::vector<std::pair<uint32_t, uint32_t>> order;
    for (uint32_t s0 = 0; s0 < geo.width(); s0 += 2) {
      for (uint32_t j = 0; j < geo.height(); ++j) {
        for (uint32_t i = s0; i < s0 + 2 && i < geo.width(); ++i) order.emplace_back(i, j);
      }
    }
    for (const auto& [i, j] : order) {
      int64_t k0 = 0, k1 = -1;
      if (!geo.RayRange(i, j, &k0, &k1)) continue;
      const uint64_t len = static_cast<uint64_t>(k1 - k0 + 1);
      if (n < before + len) {
        *u = i, *v = j, *k = static_cast<int64_t>(n - before);
        return true;
      }
      before += len;
    }
    return false;
  }

  test::TempDir tmp_;
  std::string vol_ = tmp_.File("b.vdt"), map_ = tmp_.File("g.vmt");
};

TEST_F(CompareRc, IdenticalAtViewsWidthsRoundingsSkippingAndTermination) {
  const host::Volume vol = host::LoadVdt(vol_);
  struct Run_ {
    std::string view, opts, name;
  };
  for (const Run_& c : std::vector<Run_>{
           {"30,20", "", "B 12, trunc"},
           {"-70,45", " --bits 8 --rounding nearest", "B 8, nearest"},
           {"135,-30", " --bits 16 --no-skip", "B 16, trunc"},
           {"30,20", " --ert-threshold 0.5", "B 12, trunc"},
           {"90,0", " --rounding nearest --no-skip --ert-threshold 0.7", "B 12, nearest"}}) {
    const test::CliResult r = Run(Base() + " --view " + c.view + c.opts);
    ASSERT_EQ(r.code, 0) << c.view << c.opts << ": " << r.out << r.err;
    const host::ViewGeometry geo(vol, host::ParseView(c.view, "--view"), host::BBox::Whole(vol));
    EXPECT_NE(r.out.find("identical: " + std::to_string(geo.pixels()) + " pixels in view " +
                         c.view + ", " + c.name + ", rtl raycast"),
              std::string::npos)
        << c.view << c.opts << ": " << r.out;
  }
}

// vrc compare's report of a fault struck at the frame's sample n: the
// difference at pixel (u, v) of `where`, the board's strike there at the
// ray's sample k, and the re-run ray's first differing sample k.
void ExpectFaultNamed(const std::string& out, uint64_t n, uint32_t u, uint32_t v, int64_t k,
                      const std::string& where) {
  const std::string pixel = "pixel (" + std::to_string(u) + ", " + std::to_string(v) + ")";
  EXPECT_NE(out.find("difference at " + pixel + ", " + where), std::string::npos)
      << n << ": " << out;
  EXPECT_NE(out.find("struck at " + pixel + ", sample " + std::to_string(k)), std::string::npos)
      << n << ": " << out;
  EXPECT_NE(out.find("first differing sample " + std::to_string(k) + " of "), std::string::npos)
      << n << ": " << out;
}

// A flip of A at the frame's sample n: the report names the pixel, the
// ray's sample and the datapath as the stage; the board says where it
// struck, which is where the software's values part.
TEST_F(CompareRc, AFlippedAccumulatorIsNamedToItsPixelSampleAndStage) {
  for (const uint64_t n : std::vector<uint64_t>{40, 777}) {
    uint32_t u = 0, v = 0;
    int64_t k = -1;
    ASSERT_TRUE(Locate(n, &u, &v, &k)) << n;
    const test::CliResult r = Run(Base() + " --view 30,20 --no-skip --inject-fault flip:a:3@" +
                                  std::to_string(n));
    ASSERT_EQ(r.code, 1) << n << ": " << r.out << r.err;
    ExpectFaultNamed(r.out, n, u, v, k, "view 30,20");
    EXPECT_NE(r.out.find("stage: the datapath (compositing)"), std::string::npos) << r.out;
    const std::vector<long long> rtl = AccumAfter(r.out, "    rtl      ");
    const std::vector<long long> sw = AccumAfter(r.out, "    software ");
    ASSERT_EQ(rtl.size(), 4u) << r.out;
    ASSERT_EQ(sw.size(), 4u) << r.out;
    // Only A's bit 3 differs.
    EXPECT_EQ(rtl[0] ^ sw[0], 8) << r.out;
    EXPECT_EQ(rtl[1], sw[1]) << r.out;
  }
}

// A --dir render with a box renders the view of its axis basis over the
// box: a flip of A at the frame's sample n strikes the box's view pixel,
// which the report names as the --dir image's (the box's corner added), and
// the ray re-run there finds the same sample.
TEST_F(CompareRc, AFaultInADirRenderWithABoxIsNamedToItsPixelOnTheFace) {
  const host::Volume vol = host::LoadVdt(vol_);
  const host::BBox box{{3, 2, 5}, {14, 13, 12}};
  const host::Direction dir{0, true};  // -x: the face's u is y, its v z
  const host::ViewGeometry geo(vol, host::DirBasis(dir), box);
  for (const uint64_t n : std::vector<uint64_t>{40, 300}) {
    uint32_t i = 0, j = 0;
    int64_t k = -1;
    ASSERT_TRUE(Locate(geo, n, &i, &j, &k)) << n;
    const test::CliResult r =
        Run(Base() + " --dir -x --bbox " + host::BBoxString(box) +
            " --no-skip --inject-fault flip:a:3@" + std::to_string(n));
    ASSERT_EQ(r.code, 1) << n << ": " << r.out << r.err;
    ExpectFaultNamed(r.out, n, box.lo[1] + i, box.lo[2] + j, k, "dir -x");
  }
  const test::CliResult same = Run(Base() + " --dir -x --bbox " + host::BBoxString(box));
  EXPECT_EQ(same.code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("identical: " + std::to_string(geo.pixels()) + " pixels in 1 direction"),
            std::string::npos)
      << same.out;
}

// Stuck bits of the core's own registers: a corner of the cache line, the
// table entry (the value's stage), STOP_AT and the occupancy map's bit
// (termination or skipping), each a mismatch named to its pixel; a stuck 0
// on the map's bit is masked (skipping is exact: without it the same).
TEST_F(CompareRc, StuckRegisterBitsAreCaughtAndNamedToTheirStage) {
  struct Fault {
    std::string spec, stage;
  };
  // K_HI's top bit stuck at 0: the rays' ends come sooner.
  const host::Volume vol = host::LoadVdt(vol_);
  const host::ViewGeometry geo(vol, host::BasisFromAngles(30, 20), host::BBox::Whole(vol));
  ASSERT_GT(geo.k_hi(), 1);
  int top = 0;
  while ((geo.k_hi() >> (top + 1)) != 0) ++top;
  const std::string k_hi_top = "stuck0:range:" + std::to_string(60 + top) + "@5";
  for (const Fault& f : std::vector<Fault>{
           {"stuck1:line:6@5", "stage: the sample's value or its table entry"},
           {"stuck1:entry:30@5", "stage: the sample's value or its table entry"},
           {"stuck0:stop:11@5", "stage: early termination or skipping"},
           {"stuck1:occ:0@5", "stage: early termination or skipping"},
           {"flip:basis:17@5", "first differing sample"},
           {k_hi_top, "stage: early termination or skipping"}}) {
    const test::CliResult r = Run(Base() + " --view 30,20 --inject-fault " + f.spec);
    ASSERT_EQ(r.code, 1) << f.spec << ": " << r.out << r.err;
    EXPECT_NE(r.out.find("vrc compare: difference at pixel ("), std::string::npos)
        << f.spec << ": " << r.out;
    EXPECT_NE(r.out.find("fault " + f.spec + " struck at pixel ("), std::string::npos)
        << f.spec << ": " << r.out;
    EXPECT_NE(r.out.find(f.stage), std::string::npos) << f.spec << ": " << r.out;
  }
  const test::CliResult masked = Run(Base() + " --view 30,20 --inject-fault stuck0:occ:0@5");
  EXPECT_EQ(masked.code, 0) << masked.out << masked.err;
  EXPECT_NE(masked.out.find("(the injected fault was masked)"), std::string::npos)
      << masked.out;
}

TEST_F(CompareRc, FaultsTheCoreCannotTakeAreRefusedInOneLine) {
  for (const std::string& bad :
       {std::string(" --view 30,20 --inject-fault flip:line:3@0"),
        std::string(" --view 30,20 --inject-fault stuck0:stop:17@0"),
        std::string(" --view 30,20 --inject-fault flip:fd:1@0"),
        std::string(" --view 30,20 --inject-fault stuck1:basis:162@0")}) {
    const test::CliResult r = Run(Base() + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out << r.err;
    EXPECT_TRUE(r.OneLineError()) << bad << ": " << r.err;
  }
  // A trace window is the single core's: the ray-casting core traces its frame.
  const test::CliResult w = Run("render " + vol_ + " --map " + map_ +
                                " --engine rtl --core raycast --view 30,20 --trace-window "
                                "0:1,0:1 --trace " + tmp_.File("t.fst") + " -o " +
                                tmp_.File("t.png"));
  EXPECT_EQ(w.code, 2) << w.out << w.err;
  EXPECT_TRUE(w.OneLineError()) << w.err;
  EXPECT_FALSE(std::filesystem::exists(tmp_.File("t.fst")));
  // The core's registers are its own.
  const test::CliResult r = Run("compare " + vol_ + " --map " + map_ +
                                " --view 30,20 --inject-fault stuck0:stop:3@0");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("is the ray-casting core's"), std::string::npos) << r.err;
}

// --trace-dir: the ray's frame traced, a save file of the core's signals
// (every one in the FST) opening on the failing sample, where the
// accumulators hold the report's rtl values and the datapath took the
// report's entry.
TEST_F(CompareRc, TraceDirWritesTheRaysWaveformAndTheCoresSaveFile) {
  const std::string dir = tmp_.File("traces");
  const test::CliResult r = Run(Base() + " --view 30,20 --inject-fault flip:r:5@200 --trace-dir " +
                                dir);
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  const size_t ray = r.out.find("waveform " + dir + "/");
  ASSERT_NE(ray, std::string::npos) << r.out;
  const std::string fst = r.out.substr(ray + 9, r.out.find(".fst", ray) + 4 - ray - 9);
  const std::string g = ReadText(fst.substr(0, fst.size() - 4) + ".gtkw");
  const std::string top = "vrc.vrc_rc_top.";
  for (const std::string& label :
       {"+{P z:y:x Q16, 40 bits each} " + top + "u_raygen.pos_o[119:0]",
        "+{misses} " + top + "u_cache.cnt_misses_o[31:0]",
        "+{hits} " + top + "u_cache.cnt_hits_o[31:0]", std::string("+{RAS#} vrc.sdram_ras_no"),
        "+{trilinear value} " + top + "u_sample.u_interp.value_o[15:0]",
        "+{A} " + top + "u_datapath.u_opacity.acc_q[11:0]",
        std::string("+{its entry} vrc.probe_entry_o[31:0]"),
        std::string("+{register (0 none)} vrc.fault_reg_i[3:0]")}) {
    EXPECT_NE(g.find(label + "\n"), std::string::npos) << label << "\n" << g;
  }
  EXPECT_EQ(g.find("vrc.vrc_top."), std::string::npos) << g;
  const long long t = NumberAfter(r.out, " t = ");
  ASSERT_GT(t, 0) << r.out;
  EXPECT_EQ(ReadGtkwView(g).marker, t) << g;
  // The shipped save file has the same signals (less its dump and marker).
  const std::string shipped =
      ReadText(std::string(VRC_SOURCE_DIR_DEFAULT) + "/sim/vrc_rc_datapath.gtkw");
  EXPECT_EQ(GtkwSignals(shipped), GtkwSignals(g));
  EXPECT_EQ(shipped.find("[dumpfile]"), std::string::npos);
  if (!test::HaveFst2vcd()) GTEST_SKIP() << "fst2vcd (Debian package gtkwave) is not installed";
  const test::Vcd vcd = test::Vcd::FromFst(fst);
  ASSERT_TRUE(vcd.ok()) << fst;
  EXPECT_EQ(vcd.timescale(), "1ns");
  for (const std::string& sig : GtkwSignals(g)) EXPECT_TRUE(vcd.Has(sig)) << sig;
  const std::vector<long long> rtl = AccumAfter(r.out, "    rtl      ");
  const std::vector<long long> sw = AccumAfter(r.out, "    software ");
  ASSERT_EQ(rtl.size(), 4u) << r.out;
  const std::string dp = top + "u_datapath.";
  const char* regs[4] = {"u_opacity", "u_red", "u_green", "u_blue"};
  bool changed = false;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(vcd.At(dp + regs[i] + ".acc_q", t), rtl[i]) << regs[i];
    changed |= vcd.At(dp + regs[i] + ".acc_q", t - 1) != rtl[i];
  }
  EXPECT_TRUE(changed) << "the marker's edge took the sample";
  EXPECT_NE(rtl, sw) << r.out;
  // The sample's entry on the probe port before that edge, the report's.
  const size_t entry = r.out.find("(entry 0x");
  ASSERT_NE(entry, std::string::npos) << r.out;
  EXPECT_EQ(vcd.At("vrc.probe_entry_o", t - 1),
            std::stoll(r.out.substr(entry + 9, 8), nullptr, 16))
      << r.out;
  EXPECT_EQ(vcd.At("vrc.probe_take_o", t - 1), 1);
}

// vrc regress sweeps the core: views, widths, roundings, skipping and
// termination, every case identical; a stuck bit of the cache line caught.
TEST_F(CompareRc, RegressSweepsTheCore) {
  const std::string out = tmp_.File("res");
  const test::CliResult r =
      Run("regress --volumes blobs:12:5 --cores raycast --views '30,20;-60,45' --bits 8,12 "
          "--roundings trunc,nearest --skips on,off --terminations exact,0.5 "
          "--faults none,stuck1:line:14@3 --no-progress --out " + out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadText(out + "/results.json"));
  ASSERT_EQ(j["cases"].size(), 64u) << j.dump(1);
  int skip_off = 0, lossy = 0, faults = 0;
  for (const auto& c : j["cases"]) {
    EXPECT_EQ(c["status"], "pass") << c.dump();
    const std::string id = c["id"];
    EXPECT_NE(id.find("|rtl|raycast|"), std::string::npos) << id;
    skip_off += id.find("|skip:off") != std::string::npos;
    lossy += id.find("|ert:0.5") != std::string::npos;
    if (id.find("stuck1:line:14@3") != std::string::npos) {
      ++faults;
      EXPECT_NE(c["message"].get<std::string>().find("caught at pixel ("), std::string::npos)
          << c.dump();
    }
  }
  EXPECT_EQ(skip_off, 32);
  EXPECT_EQ(lossy, 32);
  EXPECT_EQ(faults, 32);
  // Directions too (the views of their axes placed in the face): every
  // case equal to the software engine, every fault caught at a pixel.
  const test::CliResult dirs = Run("regress --volumes blobs:12:5 --cores raycast --dirs +z,-x,+y "
                                   "--bits 8 --faults none,stuck1:line:14@3 --no-progress --out " +
                                   tmp_.File("d"));
  ASSERT_EQ(dirs.code, 0) << dirs.out << dirs.err;
  const nlohmann::json dj = nlohmann::json::parse(ReadText(tmp_.File("d") + "/results.json"));
  ASSERT_EQ(dj["cases"].size(), 6u) << dj.dump();
  int dir_faults = 0;
  for (const auto& c : dj["cases"]) {
    const std::string id = c["id"].get<std::string>();
    EXPECT_EQ(id.find("view:"), std::string::npos) << id;
    EXPECT_EQ(c["status"], "pass") << c.dump();
    if (id.find("stuck1:line:14@3") != std::string::npos) {
      ++dir_faults;
      EXPECT_NE(c["message"].get<std::string>().find("caught at pixel ("), std::string::npos)
          << c.dump();
    }
  }
  EXPECT_EQ(dir_faults, 3);
}

// --coverage on the core's coverage model: its files of rtl/raycast/ are
// in the merged counts, hit.
TEST_F(CompareRc, RegressCoverageCoversTheRaycastRtl) {
  ASSERT_EQ(std::system("command -v verilator_coverage >/dev/null 2>&1"), 0)
      << "verilator_coverage not found: install verilator (scripts/install-deps.sh)";
  const std::string out = tmp_.File("cov");
  const test::CliResult r =
      Run("regress --volumes blobs:12:5 --cores raycast --views '30,20;-60,45' --skips on,off "
          "--coverage --no-progress --out " + out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json c = nlohmann::json::parse(ReadText(out + "/results.json"))["coverage"];
  EXPECT_EQ(c["cases"], 4) << c.dump(1);
  for (const std::string f : {"rtl/raycast/vrc_rc_top.sv", "rtl/raycast/vrc_rc_raygen.sv",
                              "rtl/raycast/vrc_rc_cache_nb.sv", "rtl/raycast/vrc_rc_sdram.sv",
                              "rtl/vrc_datapath.sv"}) {
    ASSERT_TRUE(c["files"].contains(f)) << f << ": " << c["files"].dump(1);
    EXPECT_GT(c["files"][f]["covered"].get<uint64_t>(), 0u) << f;
    EXPECT_LE(c["files"][f]["covered"].get<uint64_t>(), c["files"][f]["total"].get<uint64_t>());
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(out + "/coverage/merged.dat"));
  EXPECT_NE(r.out.find("regress: coverage of 4 cases: "), std::string::npos) << r.out;
}

}  // namespace
}  // namespace vrc
