// SPDX-License-Identifier: MIT
#include "host/analysis/bench_raycast.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "host/core/auto_map.h"
#include "host/core/datapath.h"
#include "host/core/map_table.h"
#include "host/core/view.h"
#include "host/io/generate.h"

namespace vrc::host {
namespace {

// `src` resampled trilinearly so that its longest axis has `size` voxels
// (voxel centres spread evenly from first to last).
Volume Resampled(const Volume& src, uint32_t size) {
  const std::array<uint32_t, 3> n = src.dims();
  const uint32_t most = std::max({n[0], n[1], n[2]});
  std::array<uint32_t, 3> m;
  for (int a = 0; a < 3; ++a) {
    m[a] = std::max<uint32_t>(2, static_cast<uint32_t>(std::lround(
                                     static_cast<double>(n[a]) * size / most)));
  }
  Volume out(m[0], m[1], m[2], src.bits());
  double s[3];
  for (int a = 0; a < 3; ++a) s[a] = static_cast<double>(n[a] - 1) / (m[a] - 1);
  for (uint32_t z = 0; z < m[2]; ++z) {
    for (uint32_t y = 0; y < m[1]; ++y) {
      for (uint32_t x = 0; x < m[0]; ++x) {
        const double p[3] = {x * s[0], y * s[1], z * s[2]};
        uint32_t i0[3], i1[3];
        double f[3];
        for (int a = 0; a < 3; ++a) {
          i0[a] = std::min(static_cast<uint32_t>(p[a]), n[a] - 1);
          i1[a] = std::min(i0[a] + 1, n[a] - 1);
          f[a] = p[a] - i0[a];
        }
        double v = 0;
        for (int c = 0; c < 8; ++c) {
          const double w = ((c & 1) ? f[0] : 1 - f[0]) * ((c & 2) ? f[1] : 1 - f[1]) *
                           ((c & 4) ? f[2] : 1 - f[2]);
          v += w * src.at((c & 1) ? i1[0] : i0[0], (c & 2) ? i1[1] : i0[1],
                          (c & 4) ? i1[2] : i0[2]);
        }
        out.at(x, y, z) = static_cast<uint16_t>(std::lround(v));
      }
    }
  }
  return out;
}

}  // namespace

std::vector<BenchScene> RaycastScenes(uint32_t size, const std::string& data_dir) {
  std::vector<BenchScene> scenes;
  BenchScene onion;
  onion.name = "shells" + std::to_string(size);
  OnionOptions oo;
  oo.dims = {size, size, size};
  onion.volume = std::make_shared<Volume>(GenerateOnion(oo));
  onion.map = PresetMap("gray", 16);
  // The same shells through a map that makes the innermost one opaque: the
  // rays that reach it stop there (early termination at A = ONE).
  BenchScene opaque;
  opaque.name = onion.name + "-opaque";
  opaque.volume = onion.volume;
  opaque.map = onion.map;
  const uint32_t inner = opaque.map.size() / 4 * 3;
  for (uint32_t v = inner; v < opaque.map.size(); ++v) {
    opaque.map.set_entry(v, WithComponent(opaque.map.entry(v), MapComponent::kA, kOpaque));
  }
  scenes.push_back(std::move(onion));
  scenes.push_back(std::move(opaque));
  if (data_dir.empty()) return scenes;
  for (BenchScene& s : BenchScenes(8, data_dir)) {
    if (s.name != "walnut") continue;
    BenchScene w;
    w.name = "walnut" + std::to_string(size);
    w.volume = std::make_shared<Volume>(Resampled(*s.volume, size));
    w.map = AutoMap(*w.volume);
    scenes.push_back(std::move(w));
  }
  return scenes;
}

std::vector<RaycastBenchRow> RunRaycastBench(const std::vector<BenchScene>& scenes,
                                             const RaycastBenchOptions& o) {
  std::vector<RaycastBenchRow> rows;
  const size_t total =
      scenes.size() * (o.views.size() * o.pipelines.size() + (o.variants ? 3 : 0));
  const auto row = [&](const BenchScene& s, const std::string& view, const std::string& variant,
                       const RaycastBoardOptions& b) {
    RenderParams p;
    p.view = ParseView(view);
    p.skip = true;
    rows.push_back({s.name, view, variant, ModelRaycastFrame(*s.volume, s.map, p, b)});
    if (o.progress) o.progress(static_cast<double>(rows.size()) / total);
  };
  for (const BenchScene& s : scenes) {
    for (const std::string& view : o.views) {
      for (int n : o.pipelines) {
        RaycastBoardOptions b = o.board;
        b.pipelines = n;
        row(s, view, "", b);
      }
    }
    if (!o.variants || o.views.empty() || o.pipelines.empty()) continue;
    RaycastBoardOptions b = o.board;
    b.pipelines = *std::max_element(o.pipelines.begin(), o.pipelines.end());
    RaycastBoardOptions fast = b;
    fast.clock_hz = 400e6 / 3;
    row(s, o.views[0], "133 MHz", fast);
    RaycastBoardOptions big = b;
    big.cache_log2 = 4;
    big.tile = 16;
    row(s, o.views[0], big.blocking_tiles ? "16 x 16 tiles, 4096 lines" : "4096 lines", big);
    big.clock_hz = fast.clock_hz;
    row(s, o.views[0], "both", big);
  }
  return rows;
}

std::string RaycastBenchText(const std::vector<RaycastBenchRow>& rows,
                             const RaycastBenchOptions& o) {
  std::string t;
  char buf[1024];
  const double n = o.size;
  const BusTiming paper = BusTiming::Paper1998();
  const double volumepro_s = 1.0 / 30;  // VolumePro 500 at 256^3
  const double paper_s = paper.PaperRenderSeconds(o.size, 12, false);
  if (o.board.blocking_tiles) {
    std::snprintf(buf, sizeof buf,
                  "\nThe ray-casting board, modelled (SystemC, sim/systemc/sc_raycast.h): core "
                  "and SDRAM at %.2f MHz, the pipeline's Fmax on the iCE40 (%s), CL %d, tiles of "
                  "%u x %u, %u-line blocking caches, compositing loop %u clocks, image read over "
                  "33 MHz PCI in DMA bursts; skipping on, early termination at A = ONE.\n",
                  o.board.clock_hz / 1e6, o.clock_source.c_str(), o.board.cas_latency,
                  o.board.tile, o.board.tile, 1u << (3 * o.board.cache_log2),
                  o.board.loop_clocks);
  } else {
    std::snprintf(buf, sizeof buf,
                  "\nThe ray-casting board, modelled (SystemC, sim/systemc/sc_raycast.h): the "
                  "wired core's pipelines (rays in strips of %u columns, a strip to a free "
                  "pipeline, %u-line non-blocking caches, leaps over empty 8^3 blocks), core and "
                  "SDRAM at %.2f MHz, the pipeline's Fmax on the iCE40 (%s), CL %d, image read "
                  "over 33 MHz PCI in DMA bursts; skipping on, early termination at A = ONE.\n",
                  o.board.strip, 1u << (3 * o.board.cache_log2), o.board.clock_hz / 1e6,
                  o.clock_source.c_str(), o.board.cas_latency);
  }
  t += buf;
  std::string last;
  for (const RaycastBenchRow& r : rows) {
    const RaycastFrame& f = r.frame;
    if (r.scene + r.view != last) {
      last = r.scene + r.view;
      std::snprintf(buf, sizeof buf,
                    "%s at %s: image %u x %u (%u units), samples inside %llu, composited %llu "
                    "(%.1f %%), leaps %llu; upload once %.0f ms (bus %.0f, SDRAM %.0f), "
                    "occupancy map %.2f ms\n",
                    r.scene.c_str(), r.view.c_str(), f.width, f.height, f.tiles,
                    static_cast<unsigned long long>(f.samples_inside),
                    static_cast<unsigned long long>(f.samples),
                    f.samples_inside ? 100.0 * f.samples / f.samples_inside : 0.0,
                    static_cast<unsigned long long>(f.leaps), 1e3 * f.upload_seconds,
                    1e3 * f.upload_bus_seconds, 1e3 * f.upload_sdram_seconds,
                    1e3 * f.map_upload_seconds);
      t += buf;
    }
    t += "  " + RaycastFrameLine(r.scene, r.view, f) +
         (r.variant.empty() ? "" : "  [what if: " + r.variant + "]") + "\n";
    std::snprintf(buf, sizeof buf,
                  "      render %.2f ms; cells missed %llu (%.1f %% of samples), bursts %llu, "
                  "bricks read %llu, row hits %.1f %%, refreshes %llu; the frame is %.1f x "
                  "VolumePro 500's 33.3 ms and 1/%.0f of the 1998 board's %.1f s along x\n",
                  1e3 * f.render_seconds, static_cast<unsigned long long>(f.cells_missed),
                  f.samples ? 100.0 * f.cells_missed / f.samples : 0.0,
                  static_cast<unsigned long long>(f.bursts),
                  static_cast<unsigned long long>(f.bricks_read),
                  f.bursts ? 100.0 * f.row_hits / f.bursts : 0.0,
                  static_cast<unsigned long long>(f.refreshes), f.frame_seconds / volumepro_s,
                  f.frame_seconds > 0 ? paper_s / f.frame_seconds : 0.0, paper_s);
    t += buf;
  }
  const uint32_t size = o.size;
  std::snprintf(buf, sizeof buf,
                "Beside it at %u^3: VolumePro 500, 30 frames/s (33.3 ms, 500 M samples/s); the "
                "1998 board (docs/BOARD.md, calibrated on Table 1) %.1f s along x and %.1f s "
                "strided (%.3f frames/s); the improved board of issue 28, two 33 MHz clocks a "
                "sample, %.2f s along x.\n",
                size, paper.PaperRenderSeconds(size, 12, false),
                paper.PaperRenderSeconds(size, 12, true),
                1.0 / paper.PaperRenderSeconds(size, 12, false), 2.0 * n * n * n / (100e6 / 3));
  t += buf;
  return t;
}

}  // namespace vrc::host
