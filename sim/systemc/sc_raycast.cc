// SPDX-License-Identifier: MIT
#include "sim/systemc/sc_raycast.h"

#define SC_INCLUDE_DYNAMIC_PROCESSES
#include <systemc>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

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
    s.first_refresh_due = c.first_refresh_due;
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

  // The wired core's state, one pipeline (RcBoardConfig::core).
  struct Core {
    int64_t ft = 0;        // the clock the next beat may reach F
    int64_t push = 0;      // the last cell's b_push: the cache takes the next from here
    int64_t last_fill = -1;
    uint64_t reqs = 0, cells = 0;
    std::vector<int64_t> fill;        // rd_valid of each request, a ring
    std::vector<int64_t> pop, leave;  // each cell's pop from the queue and leaving the output
    std::vector<RcLookup> look;
    int64_t tfree = 0;                // the table's next free clock (t_fire)
    int64_t wr_start = 0, wr_free = 0, pix_idle = 0;
    uint64_t zeros = 0;               // pixels with no sample, not yet written
    uint64_t stall = 0, beats = 0;
    // The interpolator's (the gradient's) last stage held from .first until
    // the next stage takes it at .second: the last few samples'.
    std::array<std::pair<int64_t, int64_t>, 8> iheld{}, gheld{};
    uint64_t samples = 0;  // cells that went to the table
  };

  // Cell j of sample h's cells (vrc_rc_cells): its own, then x - 1 and
  // x + 1 clamped into the volume, the same on y and z.
  RcBeat CellOfSample(const RcBeat& h, uint32_t j) const {
    RcBeat c = h;
    if (j == 0) return c;
    const uint32_t a = (j - 1) / 2;
    uint32_t* v = a == 0 ? &c.x : a == 1 ? &c.y : &c.z;
    if (j % 2) {
      *v = *v == 0 ? 0 : *v - 1;
    } else {
      *v = *v >= c_.dim_last[a] ? c_.dim_last[a] : *v + 1;
    }
    return c;
  }

  // Cell h (released from P at clock t) through the cache, the sample stage
  // and the table; `end`: its ray's last. Returns the clock the cache took it.
  // With the gradient on, a sample is 7 cells (CellOfSample): only the last
  // (`table`) goes on past the sample stage's gathering.
  int64_t CoreCell(Core& k, int p, const RcBeat& h, int64_t t, bool end, bool table,
                   int64_t* stop_seen) {
    const size_t nq = k.pop.size(), nf = k.fill.size();
    const uint64_t i = k.cells++;
    const int64_t accept = std::max(t, k.push);
    const int64_t s = accept + 1;
    RcLookup& look = k.look[i % nq];
    source_.Lookup(p, h, &look);
    const int64_t room = i >= c_.queue_cells ? k.pop[(i - c_.queue_cells) % nq] + 1 : 0;
    const auto prev = [&](uint64_t back) { return (i - back) % nq; };
    if (look.bursts == 0) {
      k.push = std::max(s, room);
    } else {
      // A missing brick's line in use by a cell still queued (or shown)
      // waits until that cell has left the output.
      int64_t s2 = s;
      const uint64_t back = std::min<uint64_t>(i, nq - 1);
      for (int pass = 0; pass < 2; ++pass) {
        for (uint64_t b = 1; b <= back; ++b) {
          const RcLookup& o = k.look[prev(b)];
          const int64_t gone = k.leave[prev(b)] + 1;
          if (gone <= s2) continue;
          bool shared = false;
          for (int u = 0; u < look.used && !shared; ++u) {
            if (!(look.missing >> u & 1)) continue;
            for (int v = 0; v < o.used; ++v) shared = shared || o.line[v] == look.line[u];
          }
          if (shared) s2 = gone;
        }
      }
      int64_t arrive = s2 + 1, take = s2;
      for (int b = 0; b < look.bursts; ++b) {
        const uint64_t n = k.reqs++;
        if (n >= c_.max_in_flight) arrive = std::max(arrive, k.fill[(n - c_.max_in_flight) % nf] + 1);
        Clocks(static_cast<uint64_t>(std::max<int64_t>(0, arrive - Edge())));
        int64_t data = 0;
        take = ctrl_.Request(arrive, false, look.addr[b], &data);
        k.fill[n % nf] = data + 1;  // rd_valid the clock after the data edge
        k.last_fill = data + 1;
        arrive = take + 1;
      }
      k.push = std::max(take, room);
      ++r_.misses;
      r_.bursts += look.bursts;
    }
    // Its bursts and every one asked for before it are in.
    const int64_t ready = std::max(k.push + 1, k.last_fill + 1);
    const int64_t pop = std::max(ready, i ? k.leave[prev(1)] : 0);
    k.pop[i % nq] = pop;
    if (!table) {
      // Gathered by the sample stage as it is shown (vrc_rc_sample).
      k.leave[i % nq] = pop + 1;
      return accept;
    }
    // Shown the clock after, it goes into the interpolator (vrc_rc_interp:
    // 3 stages, which stall as a whole only while the last holds a sample
    // the next stage does not take, so a stall's bubbles fill up) on a clock
    // it advances, and reaches its last stage after two more; with the
    // gradient, vrc_rc_gradient's 23 stages (the same rule) follow.
    const auto advance = [](const auto& held, int64_t c) {
      for (bool moved = true; moved;) {
        moved = false;
        for (const auto& [from, to] : held) {
          if (c >= from && c < to) c = to, moved = true;
        }
      }
      return c;
    };
    const auto through = [&advance](const auto& held, int64_t c, uint32_t stages) {
      for (uint32_t n = 1; n < stages; ++n) c = advance(held, c + 1);
      return c + 1;
    };
    const int64_t enter = advance(k.iheld, std::max(pop + 1, i ? k.leave[prev(1)] + 1 : 0));
    const int64_t value = through(k.iheld, enter, 3);
    const int64_t grad_in = c_.gradient_stages ? advance(k.gheld, value) : 0;
    const int64_t shown =
        c_.gradient_stages ? through(k.gheld, grad_in, c_.gradient_stages) : value;
    // The table takes a sample a clock but none while the writer writes, a
    // ray's last only once the last ray's pixel has gone to the writer, and
    // leaves a bubble after it.
    int64_t tf = std::max(shown, k.tfree);
    if (end) tf = std::max(tf, k.pix_idle);
    if (tf >= k.wr_start && tf < k.wr_free) tf = k.wr_free;
    const uint64_t n = k.samples++ % k.iheld.size();
    k.iheld[n] = {value, c_.gradient_stages ? grad_in : tf};
    k.gheld[n] = {shown, tf};
    k.leave[i % nq] = enter;
    // The clock after a shaded sample's table read is its reflectance read.
    k.tfree = tf + (end || c_.reflect ? 2 : 1);
    if (end) {
      // Captured 4 clocks on, in the writer's buffer the clock after; the
      // pixels before it with no sample first, then its own, 2 clocks each
      // (3 with MIP's values).
      const int64_t pc = c_.pixel_clocks;
      const int64_t start = std::max(tf + 5, k.wr_free);
      k.wr_start = start;
      k.wr_free = start + pc * static_cast<int64_t>(k.zeros + 1);
      k.pix_idle = start + pc * static_cast<int64_t>(k.zeros) + 1;
      k.zeros = 0;
    }
    if (h.stops) *stop_seen = tf + (h.stops == 1 ? 4 : 1);
    return accept;
  }

  void CorePipeline(int p) {
    std::vector<RcBeat> beats;
    Core k;
    const int64_t pc = c_.pixel_clocks;
    const uint32_t cells = std::max(1u, c_.cells_per_sample);
    const size_t nq = c_.queue_cells + 2;
    k.pop.assign(nq, 0);
    k.leave.assign(nq, 0);
    k.look.assign(nq, RcLookup());
    k.fill.assign(c_.max_in_flight + 1, 0);
    // The generator's first beat, tile_setup_clocks after START (its three
    // multiplier clocks), is in F two clocks later on the model's count
    // (the core's trace: fired on CYCLES' count 4, in F on 5, the model's 6;
    // the frame's clocks count from edge 0). Two clocks early, the rays
    // before the first miss ran ahead of the core's, their stops too.
    k.ft = c_.tile_setup_clocks + 2;
    k.push = c_.flush_clocks + 2;
    r_.tile_setup += static_cast<uint64_t>(k.ft);
    for (;;) {
      Clocks(static_cast<uint64_t>(std::max<int64_t>(0, k.ft - Edge())));
      const uint32_t unit = next_tile_++;
      if (unit >= source_.tiles()) break;
      const RcTileCounts n = source_.Rays(unit, p, &beats);
      r_.samples += n.samples;
      r_.leaps += n.leaps;
      r_.pixels += n.pixels;
      ++r_.tiles;
      bool held = false, any = false, absorbed = false;
      RcBeat h;
      int64_t stop_seen = INT64_MAX;
      for (size_t b = 0; b < beats.size(); ++b) {
        // After a ray's end on its last sample's beat, F is free while P's
        // sample waits for the cache: the generator's next beat gets there
        // meanwhile (and waits), so one clock of the gap has gone by.
        int64_t t = k.ft + beats[b].gap - (absorbed && beats[b].gap ? 1 : 0);
        absorbed = false;
        bool dropped_last = false;
        // An after-stop beat dropped at F (the stop seen by the clock it
        // leaves F) and the rest of its ray up to its end: the clock the
        // end reaches F. The generator's beat of the clock the stop is seen
        // leaps to the ray's end unless it is the end: that beat dropped
        // at F, the skip's bubble, the end.
        const auto drop = [&](int64_t at) {
          const int64_t leap = std::max(k.ft - 1, stop_seen) + 3;
          if (beats[b].kind == RcBeat::kEnd) {
            return std::min(at, leap);  // the end, never skipped (the beats before it are)
          }
          const RcBeat& next = beats[b + 1];
          ++r_.dropped_after_stop;
          ++b;
          if (next.kind == RcBeat::kEnd && next.joined) {
            // The ray's last sample, its end on its beat: dropped at F, the
            // end goes on from there (and F's beat takes its clock).
            dropped_last = true;
            return at;
          }
          if (next.kind == RcBeat::kEnd && next.gap == 0 && at <= stop_seen) {
            return stop_seen + 1;  // sent before the stop was seen: the generator's beat is the end
          }
          while (beats[b].kind != RcBeat::kEnd) {
            if (beats[b].kind == RcBeat::kSample) ++r_.dropped_after_stop;
            ++b;
          }
          // The generator went past k_hi: the end is a beat of its own even
          // when the ray's last sample carried it (that sample dropped too).
          dropped_last = true;
          return leap;
        };
        if (beats[b].after_stop && t >= stop_seen) t = drop(t);
        k.beats += static_cast<uint64_t>(t - k.ft);
        const int64_t arrived = t;
        if (held) {
          // P's sample goes to the cache, its cells one a clock, while F's
          // beat shows whether it ends its ray. F's sample waits in F until
          // the cache takes the last: F re-reads the stop every clock, so a
          // stop seen by then drops it there too, and P's sample goes on as
          // the ray's last.
          const int64_t offered = t;
          for (uint32_t j = 0; j < cells;) {
            if (beats[b].kind == RcBeat::kSample && beats[b].after_stop &&
                std::max(t, k.push) >= stop_seen) {
              const int64_t te = std::max(t, drop(arrived));
              k.beats += static_cast<uint64_t>(te - t);
              t = te;
              continue;
            }
            const bool last = j + 1 == cells;
            const int64_t accept = CoreCell(k, p, CellOfSample(h, j), t,
                                            beats[b].kind == RcBeat::kEnd, last, &stop_seen);
            k.stall += static_cast<uint64_t>(accept - t) + (last ? 0 : 1);
            t = accept + (last ? 0 : 1);
            ++j;
          }
          held = false;
          absorbed = beats[b].kind == RcBeat::kEnd && beats[b].joined && !dropped_last &&
                     t > offered;
        }
        const RcBeat& f = beats[b];
        const bool end = f.kind == RcBeat::kEnd;
        if (end) {
          if (!any) ++k.zeros;
          any = false;
          stop_seen = INT64_MAX;
        } else {
          h = f;
          held = true;
          any = true;
        }
        const int64_t cost = end && f.joined && !dropped_last ? 0 : 1;
        k.beats += static_cast<uint64_t>(cost);
        k.ft = t + cost;
      }
      // The unit's pixels, written by the time its last one is.
      out_.emplace(std::max(k.wr_free, k.ft) + pc * static_cast<int64_t>(k.zeros),
                   uint64_t{n.pixels} * static_cast<uint64_t>(c_.words_per_pixel));
      words_ready_.notify(sc_core::SC_ZERO_TIME);
    }
    // Drained: the last pixels with no sample, then done.
    const int64_t end = std::max({k.wr_free, k.ft, k.tfree}) + pc * static_cast<int64_t>(k.zeros);
    r_.miss_stall += k.stall;
    r_.beats += k.beats;
    r_.cells += k.cells;
    r_.loop_wait += static_cast<uint64_t>(end - k.ft);
    Clocks(static_cast<uint64_t>(std::max<int64_t>(0, end - Edge())));
    pipe_end_.push_back(static_cast<uint64_t>(end));
    render_end_ = std::max(render_end_, static_cast<uint64_t>(end));
    if (pipe_end_.size() == static_cast<size_t>(std::max(1, c_.pipelines))) {
      rendered_ = true;
      words_ready_.notify(sc_core::SC_ZERO_TIME);
    }
  }

  void Pipeline(int p) {
    if (c_.core) {
      CorePipeline(p);
      return;
    }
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
      // The core's pixels whose clock has come.
      while (!out_.empty() && out_.begin()->first <= Edge()) {
        pending_words_ += out_.begin()->second;
        out_.erase(out_.begin());
      }
      const bool all = rendered_ && out_.empty();
      if (all && !tail_read_) {  // the values after the image
        pending_words_ += c_.tail_words;
        tail_read_ = true;
      }
      if (pending_words_ >= max_words || (all && pending_words_ > 0)) {
        const uint64_t n = std::min(pending_words_, max_words);
        pending_words_ -= n;
        const sc_time start = sc_core::sc_time_stamp();
        wait(host + pci * static_cast<double>(c_.pci_burst_setup_cycles + n));
        r_.readback_seconds += (sc_core::sc_time_stamp() - start).to_seconds();
        r_.bus_words += n;
        ++r_.bus_bursts;
      } else if (all) {
        break;
      } else if (!out_.empty()) {
        wait(tck_ * static_cast<double>(out_.begin()->first - Edge()), words_ready_);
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
  bool rendered_ = false, bus_done_ = false, tail_read_ = false;
  std::vector<uint64_t> pipe_end_;
  std::multimap<int64_t, uint64_t> out_;  // the core's words of pixels, by the clock they are written
  sc_core::sc_event words_ready_, frame_done_;
  RcFrameTiming r_;
};

}  // namespace

RcFrameTiming RunRaycastFrame(const RcBoardConfig& config, RcTileSource& source) {
  Frame frame(config, source);
  return frame.Run();
}

}  // namespace vrc::sim
