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
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "host/engines/rtl/board_device.h"
#include "host/core/empty_space.h"
#include "host/core/error.h"
#include "host/driver/pci_driver.h"
#include "sim/board.h"
#include "sim/board_il.h"

namespace vrc::host {

namespace {

namespace il = sim::il_regs;

// Samples of a run sent between two reads of a ray's A (as the single
// engine's kStopCheck).
constexpr uint32_t kStopCheck = 32;
constexpr int kSlots = sim::kIlSlots;
// ID[7:5]: log2 of the ray slots.
constexpr uint32_t IdSlotBits(uint32_t id) { return (id >> 5) & 7; }
constexpr uint32_t kSlotBits = 4;
static_assert((1 << kSlotBits) == kSlots, "ID[7:5] is log2 of kIlSlots");


bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() &&
         s.compare(s.size() - end.size(), end.size(), end) == 0;
}

sim::Fault ToSimFault(const FaultSpec& f) {
  sim::Fault s;
  s.reg = f.reg == 'a'   ? sim::Fault::kA
          : f.reg == 'r' ? sim::Fault::kR
          : f.reg == 'g' ? sim::Fault::kG
                         : sim::Fault::kB;
  s.kind = f.kind == FaultSpec::Kind::kFlip     ? sim::Fault::kFlip
           : f.kind == FaultSpec::Kind::kStuck0 ? sim::Fault::kStuck0
                                                : sim::Fault::kStuck1;
  s.bit = f.bit;
  s.sample = f.sample;
  return s;
}

struct RowJob {
  const RayGeometry* g = nullptr;
  const uint16_t* vox = nullptr;
  const EmptySpace* empty = nullptr;
  uint32_t stop = 0;  // read A at the check points, stop at A >= stop
  bool check_stop = false;
  AccumImage* out = nullptr;
  // With a fault: the voxel writes of this render so far (the fault's
  // sample counter, see FaultSpec), and where its sample went.
  const FaultSpec* fault = nullptr;
  FaultReport* report = nullptr;
  uint64_t* written = nullptr;
};

// One ray slot of a group: its runs and where it is in them.
struct SlotRay {
  std::vector<SampleRun> runs;
  const uint16_t* ray = nullptr;
  size_t run = 0;        // the current run
  uint32_t i = 0;        // its next sample
  uint32_t chunk = 0;    // samples left before the next read of A
  bool used = false;     // has samples at all: cleared, read back
  bool live = false;     // samples left to send
  bool check = false;    // A is due to be read after this round
};

// The pixels u0 .. u0+n-1 of row v (n <= kSlots). Returns the samples sent.
uint64_t RenderGroup(const RowJob& j, PciDriver& drv, uint32_t u0, uint32_t n,
                     uint32_t v, std::array<SlotRay, kSlots>& slots) {
  const RayGeometry& g = *j.g;
  const int64_t step = g.Step();
  bool any = false;
  for (uint32_t s = 0; s < n; ++s) {
    SlotRay& r = slots[s];
    if (j.empty) {
      j.empty->RayRuns(g, u0 + s, v, &r.runs);
    } else {
      r.runs.assign(1, SampleRun{0, g.samples_per_ray()});
    }
    // Drop empty runs so that a live slot always has a sample to send.
    r.runs.erase(std::remove_if(r.runs.begin(), r.runs.end(),
                                [](const SampleRun& x) { return x.end <= x.begin; }),
                 r.runs.end());
    r.ray = j.vox + g.FirstSample(u0 + s, v);
    r.run = 0;
    r.used = r.live = !r.runs.empty();
    r.i = r.live ? r.runs[0].begin : 0;
    r.chunk = kStopCheck;
    r.check = false;
    any = any || r.used;
  }
  if (!any) return 0;  // nothing visible: A, C stay cleared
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
        if (*j.written == j.fault->sample) {
          j.report->fired = true;
          j.report->u = u0 + s;
          j.report->v = v;
          j.report->ray_sample = r.i;
        }
        ++*j.written;
      }
      ++sent;
      ++r.i;
      --r.chunk;
      if (r.i >= r.runs[r.run].end) {
        // The end of a run ends a chunk too; the next run starts a new one.
        ++r.run;
        r.check = j.check_stop;
        if (r.run == r.runs.size()) {
          r.live = false;
        } else {
          r.i = r.runs[r.run].begin;
        }
      } else if (r.chunk == 0) {
        r.check = j.check_stop;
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
      if ((drv.Read(il::AccBaOf(static_cast<int>(s))) & 0xffff) >= j.stop) {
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

uint64_t RenderRow(const RowJob& j, PciDriver& drv, uint32_t v,
                   std::array<SlotRay, kSlots>& slots) {
  uint64_t sent = 0;
  for (uint32_t u = j.g->u0; u < j.g->u1; u += kSlots) {
    const uint32_t n = std::min<uint32_t>(kSlots, j.g->u1 - u);
    sent += RenderGroup(j, drv, u, n, v, slots);
  }
  return sent;
}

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

class RtlIlRenderer final : public Renderer {
 public:
  explicit RtlIlRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const int bits = p.datapath.bits;
    if (!RtlInterleavedWidthAvailable(bits)) {
      std::vector<int> avail;
      for (int b : sim::BuiltIlWidths()) {
        if (RtlWidthAvailable(b)) avail.push_back(b);
      }
      throw Error("--bits " + std::to_string(bits) +
                  ": no interleaved RTL model of that width in this build "
                  "(available: " + WidthList(avail) + ")");
    }
    if (!options_.trace_path.empty() && !EndsWith(options_.trace_path, ".fst")) {
      throw Error("--trace " + options_.trace_path +
                  ": the interleaved core traces to .fst only");
    }
    if (options_.inject && (options_.fault.bit < 0 || options_.fault.bit >= bits)) {
      throw Error("--inject-fault " + FaultSpecString(options_.fault) + ": bit " +
                  std::to_string(options_.fault.bit) + " outside the " +
                  std::to_string(bits) + "-bit register (0.." +
                  std::to_string(bits - 1) + ")");
    }
    // What only the single engine models: refused, not silently ignored.
    if (options_.trace_window.on) {
      throw Error("--core interleaved: trace windows are for the single core "
                  "only (trace the whole render)");
    }
    map.Check("map");

    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.accum = AccumImage(g.width, g.height, bits);

    RowJob j;
    j.g = &g;
    j.vox = vol.data();
    j.out = &res.accum;
    FaultReport report_local;
    uint64_t written = 0;
    if (options_.inject) {
      j.fault = &options_.fault;
      j.report = options_.fault_report ? options_.fault_report : &report_local;
      *j.report = FaultReport{};
      j.written = &written;
    }
    const uint32_t one = p.datapath.One();
    std::unique_ptr<MinMaxBlocks> own_blocks;
    std::unique_ptr<EmptySpace> empty;
    if (p.skip) {
      const MinMaxBlocks* blocks = p.blocks.get();
      if (!blocks || !blocks->Fits(vol)) {
        own_blocks = std::make_unique<MinMaxBlocks>(vol, p.threads);
        blocks = own_blocks.get();
      }
      empty = std::make_unique<EmptySpace>(*blocks, map);
      j.empty = empty.get();
      j.check_stop = true;
      j.stop = one;
    }
    if (p.ert_threshold > 0) {
      j.check_stop = true;
      j.stop = std::min<uint32_t>(
          p.skip ? one : one + 1,
          static_cast<uint32_t>(p.ert_threshold * one + 0.999999));
      res.stats.lossy = p.ert_threshold < 1;
    }

    const uint32_t rows = g.v1 - g.v0;
    int threads = p.threads > 0
                      ? p.threads
                      : static_cast<int>(std::thread::hardware_concurrency());
    threads = std::max(1, std::min<int>(threads, static_cast<int>(rows)));
    // One waveform; a reproducible fault counter.
    if (!options_.trace_path.empty() || options_.inject) threads = 1;
    const sim::ModelFlavour flavour = UsesCheckedModel(options_)
                                          ? sim::ModelFlavour::kChecked
                                          : sim::ModelFlavour::kRender;

    std::atomic<uint32_t> next{g.v0};
    std::atomic<uint32_t> done{0};
    std::atomic<uint64_t> sent{0}, writes{0}, reads{0}, cycles{0};
    std::mutex error_mu;
    std::exception_ptr error;
    auto worker = [&](bool report) {
      try {
        auto board = sim::MakeBoardIl(bits, flavour);
        if (!board) {
          throw Error("rtl: no interleaved model of width " + std::to_string(bits));
        }
        if (!options_.trace_path.empty()) board->OpenTrace(options_.trace_path);
        sim::Board* raw = board.get();
        BoardDevice dev(std::move(board));
        const uint64_t cycles0 = dev.cycles();  // the reset's
        PciDriver drv(dev);
        ProbeInterleaved(drv, bits);
        drv.UploadTable(map);
        drv.SetRounding(p.datapath.rounding);
        if (options_.inject) {
          // Counted from the first voxel of the first ray, as j.written.
          sim::Fault f = ToSimFault(options_.fault);
          f.sample += raw->samples();
          raw->InjectFault(f);
        }
        std::array<SlotRay, kSlots> slots;
        uint64_t my_sent = 0;
        for (;;) {
          const uint32_t v = next.fetch_add(1);
          if (v >= g.v1) break;
          my_sent += RenderRow(j, drv, v, slots);
          const uint32_t d = done.fetch_add(1) + 1;
          if (report && p.progress && (d % 16 == 0 || d == rows)) {
            p.progress(static_cast<double>(d) / rows);
          }
        }
        if (j.report && raw->fault_fired()) j.report->cycle = raw->fault_cycle();
        dev.board().CloseTrace();
        sent += my_sent;
        writes += drv.bus_writes();
        reads += drv.bus_reads();
        cycles += dev.cycles() - cycles0;
      } catch (...) {
        next = g.v1;  // the others stop too
        std::lock_guard<std::mutex> lock(error_mu);
        if (!error) error = std::current_exception();
      }
    };
    if (!(j.empty && j.empty->AllEmpty())) {
      std::vector<std::thread> pool;
      for (int t = 1; t < threads; ++t) pool.emplace_back(worker, false);
      worker(true);
      for (auto& t : pool) t.join();
    }
    if (error) {
      try {
        std::rethrow_exception(error);
      } catch (const Error&) {
        throw;
      } catch (const std::exception& e) {
        throw Error(std::string("rtl: ") + e.what());
      }
    }
    if (p.progress) p.progress(1.0);

    res.stats.model_flavour = sim::FlavourName(flavour);
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = sent;
    res.stats.bus_writes = writes;
    res.stats.bus_reads = reads;
    res.stats.cycles = cycles;
    res.stats.seconds = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - start)
                            .count();
    return res;
  }

 private:
  RtlOptions options_;
};

}  // namespace

std::unique_ptr<Renderer> MakeRtlInterleavedRenderer(const RtlOptions& options) {
  return std::make_unique<RtlIlRenderer>(options);
}

bool RtlInterleavedWidthAvailable(int bits) {
  const std::vector<int> built = sim::BuiltIlWidths();
  return std::find(built.begin(), built.end(), bits) != built.end() &&
         RtlWidthAvailable(bits);
}

uint32_t RtlInterleavedBoardId(int bits) {
  auto board = sim::MakeBoardIl(bits);
  return board ? board->Read(regs::kId) : 0;
}

}  // namespace vrc::host
