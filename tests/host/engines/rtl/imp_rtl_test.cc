// SPDX-License-Identifier: MIT
// The rtl engine's improved core (--engine rtl --core improved, sim/board_imp.h
// behind the one hardware render loop): raw accumulators (and MIP's values)
// equal the software engine's for plain, one- and two-sided shaded,
// gradient-opacity and MIP / MinIP renders, at axes and at an angle, every
// built width, both roundings; a fault in the shading stage's registers or
// in m changes them where the report says it struck, and the probed ray
// finds the sample; such faults are refused on the 1998 cores.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "host/core/error.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/engines/rtl/rtl_imp_engine.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

enum class Kind { kPlain, kOneSided, kTwoSided, kGradientOpacity, kBoth, kMip, kMinip };
const char* KindName(Kind k) {
  switch (k) {
    case Kind::kPlain: return "plain";
    case Kind::kOneSided: return "shade";
    case Kind::kTwoSided: return "shade two-sided";
    case Kind::kGradientOpacity: return "gradient opacity";
    case Kind::kBoth: return "shade and gradient opacity";
    case Kind::kMip: return "mip";
    default: return "minip";
  }
}

// A smooth field plus noise: gradients point every way, magnitudes spread.
Volume SmoothVolume(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz, int bits) {
  Volume v(nx, ny, nz, bits);
  const double top = v.max_value();
  const double cx = nx / 2.0, cy = ny / 2.0, cz = nz / 2.0;
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        const double r = std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
        const double f = 0.5 + 0.5 * std::cos(r * 0.9) + 0.15 * (rng() % 100) / 100.0;
        v.at(x, y, z) = static_cast<uint16_t>(std::min(top, std::max(0.0, f * top * 0.85)));
      }
    }
  }
  return v;
}

RenderParams Params(Kind k, int bits, Rounding r, int view, std::mt19937& rng) {
  RenderParams p;
  p.datapath = {bits, r};
  p.threads = 2;
  p.skip = rng() % 2;
  if (view == 0) p.dir = Direction{1, false};  // -y
  if (view == 1) p.dir = Direction{0, true};   // +x
  if (view == 2) p.view = BasisFromAngles(30, 20);
  if (k == Kind::kMip) p.mode = RenderMode::kMip;
  if (k == Kind::kMinip) p.mode = RenderMode::kMinip;
  if (k == Kind::kPlain || p.mode != RenderMode::kComposite) return p;
  auto s = std::make_shared<ShadeSetup>();
  s->shade = k != Kind::kGradientOpacity;
  s->two_sided = k == Kind::kTwoSided;
  if (k == Kind::kTwoSided) s->light = std::array<double, 3>{0.6, -0.48, 0.64};
  if (k == Kind::kGradientOpacity || k == Kind::kBoth) {
    s->gradient_opacity.resize(kMagEntries);
    for (auto& f : s->gradient_opacity) f = static_cast<uint8_t>(rng() % 129);
  }
  p.shade = s;
  return p;
}

std::unique_ptr<Renderer> Improved(const RtlOptions& base = {}) {
  RtlOptions o = base;
  o.core = "improved";
  return MakeRtlRenderer(o);
}

std::string FirstDifference(const AccumImage& a, const AccumImage& b) {
  if (a.width != b.width || a.height != b.height) return "sizes differ";
  for (uint32_t v = 0; v < a.height; ++v) {
    for (uint32_t u = 0; u < a.width; ++u) {
      if (a.at(u, v) != b.at(u, v)) return "pixel " + std::to_string(u) + "," + std::to_string(v);
    }
  }
  return "";
}

TEST(RtlImproved, EveryKindMatchesTheSoftwareEngine) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  auto sw = MakeSoftwareRenderer();
  int checked = 0;
  for (int bits : RtlImprovedWidths()) {
    const Volume vol = SmoothVolume(rng, 11, 9, 7, bits);
    MapTable map = test::RandomMap(rng, bits);
    for (uint32_t i = 0; i < map.size() / 8; ++i) map.set_entry(i, map.entry(i) & 0x00ffffffu);
    for (Kind k : {Kind::kPlain, Kind::kOneSided, Kind::kTwoSided, Kind::kGradientOpacity,
                   Kind::kBoth, Kind::kMip, Kind::kMinip}) {
      for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
        for (int view = 0; view < 3; ++view) {
          const RenderParams p = Params(k, bits, r, view, rng);
          const std::string what = std::string(KindName(k)) + " B=" + std::to_string(bits) +
                                   " " + RoundingName(r) + " view " + std::to_string(view) +
                                   " seed " + std::to_string(seed);
          const RenderResult a = Improved()->Render(vol, map, p);
          const RenderResult b = sw->Render(vol, map, p);
          ASSERT_EQ(FirstDifference(a.accum, b.accum), "") << what;
          EXPECT_EQ(a.engine, "rtl") << what;
          EXPECT_EQ(a.stats.samples_total, b.stats.samples_total) << what;
          if (p.mode != RenderMode::kComposite) {
            EXPECT_EQ(a.values, b.values) << what;
          } else if (p.shaded()) {
            RenderParams plain = p;
            plain.shade.reset();
            EXPECT_NE(FirstDifference(a.accum, sw->Render(vol, map, plain).accum), "")
                << what << ": the stage did nothing";
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 0) << "no improved model built";
}

// One shaded render with a fault flipped in each of the stage's registers
// (and m in MIP): the accumulators differ from the software engine's at the
// pixel the report names, and the probed ray, re-run with the fault where it
// struck, differs from the contract first at that sample.
TEST(RtlImproved, FaultsInTheStageChangeTheAccumulatorsWhereTheyStruck) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  auto sw = MakeSoftwareRenderer();
  for (int bits : RtlImprovedWidths()) {
    const Volume vol = SmoothVolume(rng, 9, 8, 7, bits);
    MapTable map = test::RandomMap(rng, bits);
    for (uint32_t i = 0; i < map.size(); ++i) map.set_entry(i, (map.entry(i) & 0x00ffffffu) | 20u << 24);
    for (const char* spec : {"flip:fd:6@100", "flip:fs:5@77", "flip:ag:4@130", "flip:rs:7@90",
                             "flip:m:" , "flip:a:2@60"}) {
      std::string s = spec;
      const bool mip = s == "flip:m:";
      // The top bit of m as the last sample of a ray (8 along -y) updates it.
      if (mip) s += std::to_string(bits - 1) + "@207";
      const RenderParams p = Params(mip ? Kind::kMip : Kind::kOneSided, bits, Rounding::kTrunc, 0, rng);
      FaultReport report;
      RtlOptions o;
      o.inject = true;
      o.fault = ParseFaultSpec(s, "fault");
      o.fault_report = &report;
      const std::string what = s + " B=" + std::to_string(bits) + " seed " + std::to_string(seed);
      const RenderResult a = Improved(o)->Render(vol, map, p);
      const RenderResult b = sw->Render(vol, map, p);
      ASSERT_TRUE(report.fired) << what;
      EXPECT_GT(report.cycle, 0u) << what;
      const Accum got = a.accum.at(report.u, report.v), want = b.accum.at(report.u, report.v);
      if (mip) {
        const size_t i = size_t{report.v} * a.accum.width + report.u;
        EXPECT_NE(a.values[i], b.values[i]) << what;
        continue;
      }
      EXPECT_NE(got, want) << what << " at " << report.u << "," << report.v;
      // Only that pixel: a flip strikes one sample.
      AccumImage only = b.accum;
      only.set(report.u, report.v, got);
      EXPECT_EQ(FirstDifference(a.accum, only), "") << what;
      // The probed ray, the fault at its sample: agrees before it, not after.
      RtlOptions po;
      po.core = "improved";
      po.inject = true;
      po.fault = o.fault;
      po.fault.sample = report.ray_sample;
      const std::vector<RaySample> ray = ProbeRay(vol, map, p, report.u, report.v, po);
      RtlOptions clean;
      clean.core = "improved";
      const std::vector<RaySample> ok = ProbeRay(vol, map, p, report.u, report.v, clean);
      ASSERT_EQ(ray.size(), ok.size()) << what;
      ASSERT_GT(ray.size(), report.ray_sample) << what;
      EXPECT_EQ(ok.back().accum, want) << what << ": the clean probe ends as the render";
      EXPECT_EQ(ray.back().accum, got) << what << ": the faulty probe ends as the faulty render";
      for (uint32_t i = 0; i < report.ray_sample; ++i) {
        EXPECT_EQ(ray[i].accum, ok[i].accum) << what << " sample " << i;
      }
      EXPECT_NE(ray[report.ray_sample].accum, ok[report.ray_sample].accum) << what;
    }
  }
}

// --trace: the improved core's whole render as an FST waveform (its
// checked model traces); a trace window is the single core's.
TEST(RtlImproved, TracesTheWholeRenderNotAWindow) {
  if (RtlImprovedWidths().empty()) GTEST_SKIP() << "no improved model built";
  std::mt19937 rng(test::Seed());
  const int bits = RtlImprovedWidths().front();
  const Volume vol = SmoothVolume(rng, 5, 4, 3, bits);
  const MapTable map = test::RandomMap(rng, bits);
  const std::string fst = ::testing::TempDir() + "imp_trace.fst";
  std::remove(fst.c_str());
  RtlOptions o;
  o.trace_path = fst;
  RenderParams p;
  p.datapath.bits = bits;
  const RenderResult r = Improved(o)->Render(vol, map, p);
  EXPECT_EQ(r.stats.model_flavour, "checked");
  std::FILE* f = std::fopen(fst.c_str(), "rb");
  ASSERT_NE(f, nullptr) << fst;
  std::fseek(f, 0, SEEK_END);
  EXPECT_GT(std::ftell(f), 1000) << "an FST of the render's clocks";
  std::fclose(f);
  std::remove(fst.c_str());
  o.trace_window = ParseTraceWindow("0:1,0:1", "w");
  EXPECT_THROW(Improved(o)->Render(vol, map, p), Error);
}

TEST(RtlImproved, StageFaultsAreRefusedElsewhereAndFlipOnly) {
  const Volume vol(4, 4, 4, 8);
  const MapTable map(8);
  RenderParams p;
  for (const char* core : {"single", "interleaved"}) {
    RtlOptions o;
    o.core = core;
    o.inject = true;
    o.fault = ParseFaultSpec("flip:fd:1@0", "f");
    try {
      MakeRtlRenderer(o)->Render(vol, map, p);
      ADD_FAILURE() << core << " took a stage fault";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--core improved"), std::string::npos) << e.what();
    }
  }
  RtlOptions o;
  o.inject = true;
  o.fault = ParseFaultSpec("stuck1:fs:1@0", "f");
  EXPECT_THROW(Improved(o)->Render(vol, map, p), UsageError);
  o.fault = ParseFaultSpec("flip:fd:8@0", "f");  // Fd is 8 bits
  EXPECT_THROW(Improved(o)->Render(vol, map, p), Error);
  EXPECT_EQ(FaultSpecString(ParseFaultSpec("flip:ag:3@7", "f")), "flip:ag:3@7");
  EXPECT_THROW(ParseFaultSpec("flip:fx:3@7", "f"), Error);
}

}  // namespace
}  // namespace vrc::host
