// SPDX-License-Identifier: MIT
// The hardware engine on the ray-interleaved core. A row is cut into groups
// of up to kIlSlots pixels, one ray slot a pixel: CLEAR, then rounds in which
// every ray with samples left sends its next one to its slot's VOXEL[s]
// (docs/FPGA.md), so consecutive writes go to different slots and the
// pipeline takes one a clock; then two reads a ray, ACC_RG[s] and ACC_BA[s].
// Skipping is the single engine's, ray by ray: only the samples outside the
// map's empty blocks (host/core/empty_space.h) are sent, and each ray's A is read
// at the same points as the single engine reads it (after every kStopCheck
// samples of a run and at the end of each run); a ray stops at A >= stop.
// One board (its own Verilated model) a thread, rows shared between them.
#include "host/engines/rtl/rtl_il_engine.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "host/core/empty_space.h"
#include "host/core/error.h"
#include "host/driver/pci_driver.h"
#include "host/engines/hardware/render_loop.h"
#include "host/engines/rtl/board_device.h"
#include "sim/board.h"
#include "sim/board_il.h"

namespace vrc::host {

namespace {

namespace il = sim::il_regs;

constexpr int kSlots = sim::kIlSlots;
// ID[7:5]: log2 of the ray slots.
constexpr uint32_t IdSlotBits(uint32_t id) { return (id >> 5) & 7; }
constexpr uint32_t kSlotBits = 4;
static_assert((1 << kSlotBits) == kSlots, "ID[7:5] is log2 of kIlSlots");

// One ray slot of a group: its runs and where it is in them.
struct SlotRay {
  std::vector<SampleRun> runs;
  std::vector<uint16_t> samples;  // a view's resampled ray
  const uint16_t* ray = nullptr;
  size_t run = 0;        // the current run
  uint32_t i = 0;        // its next sample
  uint32_t chunk = 0;    // samples left before the next read of A
  bool used = false;     // has samples at all: cleared, read back
  bool live = false;     // samples left to send
  bool check = false;    // A is due to be read after this round
};

// Loads the rays of pixels u0 .. u0+n-1 of row v into their slots; whether
// any of them has samples to send.
bool LoadSlots(const RowJob& j, uint32_t u0, uint32_t n, uint32_t v,
               std::array<SlotRay, kSlots>& slots) {
  bool any = false;
  for (uint32_t s = 0; s < n; ++s) {
    SlotRay& r = slots[s];
    if (j.view) {
      // At an angle the host resamples the ray; its samples go as voxels.
      j.view->Samples(u0 + s, v, &r.samples);
      r.runs.assign(1, SampleRun{0, static_cast<uint32_t>(r.samples.size())});
      r.ray = r.samples.data();
    } else if (j.empty) {
      j.empty->RayRuns(*j.g, u0 + s, v, &r.runs);
    } else {
      r.runs.assign(1, SampleRun{0, j.g->samples_per_ray()});
    }
    // Drop empty runs so that a live slot always has a sample to send.
    r.runs.erase(std::remove_if(r.runs.begin(), r.runs.end(),
                                [](const SampleRun& x) { return x.end <= x.begin; }),
                 r.runs.end());
    if (!j.view) r.ray = j.vox + j.g->FirstSample(u0 + s, v);
    r.run = 0;
    r.used = r.live = !r.runs.empty();
    r.i = r.live ? r.runs[0].begin : 0;
    r.chunk = kStopCheck;
    r.check = false;
    any = any || r.used;
  }
  return any;
}

// The pixels u0 .. u0+n-1 of row v (n <= kSlots). Returns the samples sent.
uint64_t RenderGroup(const RowJob& j, PciDriver& drv, uint32_t u0, uint32_t n,
                     uint32_t v, std::array<SlotRay, kSlots>& slots,
                     uint64_t* written) {
  const int64_t step = j.view ? 1 : j.g->Step();
  if (!LoadSlots(j, u0, n, v, slots)) return 0;  // nothing visible: A, C stay cleared
  drv.Write(regs::kClear, 0);
  uint64_t sent = 0;
  for (bool more = true; more;) {
    more = false;
    bool checks = false;
    for (uint32_t s = 0; s < n; ++s) {
      SlotRay& r = slots[s];
      if (!r.live) continue;
      drv.Write(il::VoxelOf(static_cast<int>(s)),
                r.ray[step * static_cast<int64_t>(r.i)]);
      if (j.fault) {
        if (*written == j.fault->sample) {
          j.report->fired = true;
          j.report->u = u0 + s;
          j.report->v = v;
          j.report->ray_sample = r.i;
        }
        ++*written;
      }
      ++sent;
      ++r.i;
      --r.chunk;
      if (r.i >= r.runs[r.run].end) {
        // The end of a run ends a chunk too; the next run starts a new one.
        ++r.run;
        r.check = j.stop.checks();
        if (r.run == r.runs.size()) {
          r.live = false;
        } else {
          r.i = r.runs[r.run].begin;
        }
      } else if (r.chunk == 0) {
        r.check = j.stop.checks();
      }
      if (r.check) checks = true;
      more = more || r.live;
    }
    if (!checks) continue;
    for (uint32_t s = 0; s < n; ++s) {
      SlotRay& r = slots[s];
      if (!r.check) continue;
      r.check = false;
      r.chunk = kStopCheck;
      if (!r.live) continue;  // nothing left to save
      if ((drv.Read(il::AccBaOf(static_cast<int>(s))) & 0xffff) >= j.stop.at) {
        r.live = false;
      }
    }
    more = false;
    for (uint32_t s = 0; s < n; ++s) more = more || slots[s].live;
  }
  for (uint32_t s = 0; s < n; ++s) {
    if (!slots[s].used) continue;
    const uint32_t rg = drv.Read(il::AccRgOf(static_cast<int>(s)));
    const uint32_t ba = drv.Read(il::AccBaOf(static_cast<int>(s)));
    j.out->set(u0 + s, v, Accum{rg >> 16, rg & 0xffff, ba >> 16, ba & 0xffff});
  }
  return sent;
}

// The rows of one board: groups of kSlots pixels.
class InterleavedSender final : public RowSender {
 public:
  InterleavedSender(const RowJob& job, PciDriver& drv) : j_(job), drv_(drv) {}

  uint64_t SendRow(uint32_t v) override {
    uint64_t sent = 0;
    for (uint32_t u = j_.u_begin; u < j_.u_end; u += kSlots) {
      const uint32_t n = std::min<uint32_t>(kSlots, j_.u_end - u);
      sent += RenderGroup(j_, drv_, u, n, v, slots_, &written_);
    }
    return sent;
  }

 private:
  const RowJob& j_;
  PciDriver& drv_;
  std::array<SlotRay, kSlots> slots_;
  // With a fault: the voxel writes of this render so far (the fault's
  // sample counter, see FaultSpec; a render with a fault has one board).
  uint64_t written_ = 0;
};

// Probes the board and checks that it is the interleaved core.
void ProbeInterleaved(PciDriver& drv, int bits) {
  drv.Probe(bits);
  const uint32_t id = drv.Read(regs::kId);
  if (IdSlotBits(id) != kSlotBits) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08x", static_cast<unsigned>(id));
    throw Error(std::string("board: ID ") + hex + ": [7:5] is not log2 of " +
                std::to_string(kSlots) + " ray slots (not the interleaved core)");
  }
}

class InterleavedCore final : public BoardCore {
 public:
  void Check(const RtlOptions& options, int bits) const override {
    if (!options.coverage_path.empty()) {
      throw Error("coverage: the interleaved core has no coverage model (the single core has)");
    }
    if (!RtlInterleavedWidthAvailable(bits)) {
      std::vector<int> avail;
      for (int b : sim::BuiltIlWidths()) {
        if (RtlWidthAvailable(b)) avail.push_back(b);
      }
      throw Error("--bits " + std::to_string(bits) +
                  ": no interleaved RTL model of that width in this build "
                  "(available: " + WidthList(avail) + ")");
    }
    CheckTracePath(options.trace_path, false);
    // What only the single engine models: refused, not silently ignored.
    if (options.trace_window.on) {
      throw Error("--core interleaved: trace windows are for the single core "
                  "only (trace the whole render)");
    }
  }
  std::unique_ptr<BoardUnit> MakeUnit(int bits, const RtlOptions& options) const override {
    return MakeRtlBoard(sim::MakeBoardIl(bits, FlavourFor(options)));
  }
  std::string Flavour(const RtlOptions& options) const override {
    return sim::FlavourName(FlavourFor(options));
  }
  void Probe(PciDriver& drv, int bits) const override { ProbeInterleaved(drv, bits); }
  std::unique_ptr<RowSender> MakeSender(const RowJob& job, PciDriver& drv,
                                        BoardUnit&) const override {
    return std::make_unique<InterleavedSender>(job, drv);
  }
};

class RtlIlRenderer final : public Renderer {
 public:
  explicit RtlIlRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }
  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    return RenderOnBoards(InterleavedCore(), options_, vol, map, params);
  }

 private:
  RtlOptions options_;
};

}  // namespace

std::unique_ptr<Renderer> MakeRtlInterleavedRenderer(const RtlOptions& options) {
  return std::make_unique<RtlIlRenderer>(options);
}

std::vector<int> RtlInterleavedWidths() {
  std::vector<int> out;
  for (int b : sim::BuiltIlWidths()) {
    if (RtlWidthAvailable(b)) out.push_back(b);
  }
  return out;
}

bool RtlInterleavedWidthAvailable(int bits) {
  const std::vector<int> w = RtlInterleavedWidths();
  return std::find(w.begin(), w.end(), bits) != w.end();
}

uint32_t RtlInterleavedBoardId(int bits) {
  auto board = sim::MakeBoardIl(bits);
  return board ? board->Read(regs::kId) : 0;
}

}  // namespace vrc::host
