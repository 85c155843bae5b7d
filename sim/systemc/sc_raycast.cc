// SPDX-License-Identifier: MIT
#include "sim/systemc/sc_raycast.h"

#define SC_INCLUDE_DYNAMIC_PROCESSES
#include <systemc>

#include <algorithm>
#include <cmath>

namespace vrc::sim {
namespace {

using sc_core::sc_time;
using sc_core::wait;

class Frame {
 public:
  Frame(const RcBoardConfig& c, RcTileSource& source)
      : c_(c), source_(source), ctrl_(CtrlConfig(c)),
        tck_(1.0 / c.clock_hz, sc_core::SC_SEC), t0_(sc_core::sc_time_stamp()) {
    ctrl_.set_log(c.sdram_log);
  }

  RcFrameTiming Run() {
    const int n = std::max(1, c_.pipelines);
    for (int p = 0; p < n; ++p) {
      sc_core::sc_spawn([this, p] { Pipeline(p); });
    }
    sc_core::sc_spawn([this] { Bus(); });
    while (!bus_done_) wait(frame_done_);
    r_.pipelines = n;
    r_.clock_hz = c_.clock_hz;
    r_.render_clocks = render_end_;
    r_.frame_clocks = Edge();
    r_.frame_seconds = (sc_core::sc_time_stamp() - t0_).to_seconds();
    r_.render_seconds = static_cast<double>(render_end_) / c_.clock_hz;
    for (uint64_t end : pipe_end_) r_.idle += render_end_ - end;
    r_.sdram = ctrl_.stats();
    r_.refresh_held = ctrl_.stats().refresh_stall_edges;
    ctrl_.IdleUntil(Edge());  // the refreshes while the host reads the last pixels
    return r_;
  }

 private:
  static SdramCtrlConfig CtrlConfig(const RcBoardConfig& c) {
    SdramCtrlConfig s;
    s.timing.tck_ns = 1e9 / c.clock_hz;
    s.cas_latency = c.cas_latency;
    s.refresh_ns = c.refresh_ns;
    return s;
  }
  // The clock edge of now, from the frame's start.
  int64_t Edge() const {
    return static_cast<int64_t>(
        std::llround((sc_core::sc_time_stamp() - t0_).to_seconds() * c_.clock_hz));
  }
  void Clocks(uint64_t n) {
    if (n) wait(tck_ * static_cast<double>(n));
  }

  void Pipeline(int p) {
    std::vector<RcOp> ops;
    for (;;) {
      const uint32_t tile = next_tile_++;
      if (tile >= source_.tiles()) break;
      const RcTileCounts k = source_.Walk(tile, p, &ops);
      r_.samples += k.samples;
      r_.leaps += k.leaps;
      r_.loop_wait += k.loop_wait;
      r_.pixels += k.pixels;
      ++r_.tiles;
      Clocks(c_.tile_setup_clocks);
      r_.tile_setup += c_.tile_setup_clocks;
      for (const RcOp& op : ops) {
        Clocks(op.run);
        if (op.bursts == 0) continue;
        // The cell of this clock's slot misses (ServeCacheMiss).
        const int64_t t = Edge();
        const int64_t next = ServeCacheMiss(ctrl_, t, op.addr, op.bursts);
        ++r_.misses;
        r_.bursts += op.bursts;
        r_.miss_stall += static_cast<uint64_t>(next - 1 - t);
        Clocks(static_cast<uint64_t>(next - t));
      }
      // The tile's pixels into the output buffer the host reads.
      pending_words_ += uint64_t{k.pixels} * static_cast<uint64_t>(c_.words_per_pixel);
      words_ready_.notify(sc_core::SC_ZERO_TIME);
    }
    const uint64_t end = static_cast<uint64_t>(Edge());
    pipe_end_.push_back(end);
    render_end_ = std::max(render_end_, end);
    if (pipe_end_.size() == static_cast<size_t>(std::max(1, c_.pipelines))) {
      rendered_ = true;
      words_ready_.notify(sc_core::SC_ZERO_TIME);
    }
  }

  // The host's DMA reads of the output buffer: a burst when a whole one is
  // there, the rest after the last tile.
  void Bus() {
    const uint64_t max_words = static_cast<uint64_t>(std::max(1, c_.pci_burst_words));
    const sc_time pci(1.0 / c_.pci_hz, sc_core::SC_SEC);
    const sc_time host(c_.host_burst_overhead_s, sc_core::SC_SEC);
    for (;;) {
      if (pending_words_ >= max_words || (rendered_ && pending_words_ > 0)) {
        const uint64_t n = std::min(pending_words_, max_words);
        pending_words_ -= n;
        const sc_time start = sc_core::sc_time_stamp();
        wait(host + pci * static_cast<double>(c_.pci_burst_setup_cycles + n));
        r_.readback_seconds += (sc_core::sc_time_stamp() - start).to_seconds();
        r_.bus_words += n;
        ++r_.bus_bursts;
      } else if (rendered_) {
        break;
      } else {
        wait(words_ready_);
      }
    }
    bus_done_ = true;
    frame_done_.notify(sc_core::SC_ZERO_TIME);
  }

  const RcBoardConfig& c_;
  RcTileSource& source_;
  SdramCtrlModel ctrl_;
  const sc_time tck_, t0_;
  uint32_t next_tile_ = 0;
  uint64_t pending_words_ = 0, render_end_ = 0;
  bool rendered_ = false, bus_done_ = false;
  std::vector<uint64_t> pipe_end_;
  sc_core::sc_event words_ready_, frame_done_;
  RcFrameTiming r_;
};

}  // namespace

RcFrameTiming RunRaycastFrame(const RcBoardConfig& config, RcTileSource& source) {
  Frame frame(config, source);
  return frame.Run();
}

}  // namespace vrc::sim
