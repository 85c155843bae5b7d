// The hardware engine: every ray becomes bus transactions on the simulated
// board, exactly as the 1998 driver sent them: clear, one write a voxel in
// visiting order, two reads for the accumulators. With skipping on, the
// driver leaves out what DATAPATH.md shows is exact to leave out: the
// samples of blocks the map makes empty (host/core/empty_space.h) and whatever
// follows A = ONE, which it learns by reading A every kStopCheck samples.
// Rows are shared between threads, one board (its own Verilated model and
// context) a thread.
#include "host/engines/rtl/rtl_engine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <exception>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "host/driver/bus_timing.h"
#include "host/engines/rtl/board_device.h"
#include "host/core/empty_space.h"
#include "host/core/geometry.h"
#include "host/core/error.h"
#include "host/driver/pci_driver.h"
#include "host/engines/rtl/rtl_il_engine.h"
#include "sim/board.h"

namespace vrc::host {

namespace {

// Samples sent between two reads of A when a ray may stop early.
constexpr uint32_t kStopCheck = 32;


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

void CheckFaultBit(const FaultSpec& f, int bits) {
  if (f.bit < 0 || f.bit >= bits) {
    throw Error("--inject-fault " + FaultSpecString(f) + ": bit " +
                std::to_string(f.bit) + " outside the " + std::to_string(bits) +
                "-bit register (0.." + std::to_string(bits - 1) + ")");
  }
}

// A .vcd trace is recorded as FST next to it and converted at the end.
std::string FstPathFor(const std::string& trace) {
  return EndsWith(trace, ".vcd") ? trace + ".tmp.fst" : trace;
}

void FinishTrace(const std::string& trace) {
  if (!EndsWith(trace, ".vcd")) return;
  const std::string fst = FstPathFor(trace), tmp = trace + ".tmp";
  const std::string cmd = "fst2vcd -f '" + fst + "' -o '" + tmp + "' >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  std::filesystem::remove(fst, ec);
  if (rc != 0) {
    std::filesystem::remove(tmp, ec);
    throw Error("--trace " + trace +
                ": fst2vcd (GTKWave) failed or is not installed; use a .fst file");
  }
  std::filesystem::rename(tmp, trace, ec);
  if (ec) throw Error("--trace " + trace + ": cannot write: " + ec.message());
}

struct RowJob {
  const RayGeometry* g = nullptr;
  const uint16_t* vox = nullptr;
  const EmptySpace* empty = nullptr;
  uint32_t stop = 0;  // read A every kStopCheck samples, stop at A >= stop
  bool check_stop = false;
  AccumImage* out = nullptr;
  sim::Board* board = nullptr;
  TraceWindow window;           // gate the trace to these rays
  const FaultSpec* fault = nullptr;  // locate where it strikes
  FaultReport* report = nullptr;
};

// One ray per pixel of row v. Returns the samples sent.
uint64_t RenderRow(const RowJob& j, PciDriver& drv, uint32_t v,
                   std::vector<SampleRun>& runs) {
  const RayGeometry& g = *j.g;
  const int64_t step = g.Step();
  uint64_t sent = 0;
  for (uint32_t u = g.u0; u < g.u1; ++u) {
    if (j.empty) {
      j.empty->RayRuns(g, u, v, &runs);
      if (runs.empty()) continue;  // nothing visible: A, C stay cleared
    } else {
      runs.assign(1, SampleRun{0, g.samples_per_ray()});
    }
    const uint16_t* ray = j.vox + g.FirstSample(u, v);
    if (j.window.on) j.board->SetTraceGate(j.window.Contains(u, v));
    drv.Clear();
    bool stopped = false;
    for (const SampleRun& r : runs) {
      for (uint32_t i = r.begin; i < r.end && !stopped;) {
        const uint32_t n = j.check_stop ? std::min(r.end - i, kStopCheck)
                                        : r.end - i;
        const uint64_t s0 = j.fault ? j.board->samples() : 0;
        drv.WriteVoxels(ray + step * static_cast<int64_t>(i), n, step);
        if (j.fault && !j.report->fired && j.fault->sample >= s0 &&
            j.fault->sample < s0 + n) {
          j.report->fired = true;
          j.report->u = u;
          j.report->v = v;
          j.report->ray_sample = i + static_cast<uint32_t>(j.fault->sample - s0);
        }
        sent += n;
        i += n;
        if (j.check_stop) {
          stopped = (drv.Read(regs::kAccBA) & 0xffff) >= j.stop;
        }
      }
      if (stopped) break;
    }
    j.out->set(u, v, drv.ReadAccum());
  }
  return sent;
}

class RtlRenderer final : public Renderer {
 public:
  explicit RtlRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const int bits = p.datapath.bits;
    if (!RtlWidthAvailable(bits)) {
      throw Error("--bits " + std::to_string(bits) +
                  ": no RTL model of that width in this build (available: " +
                  WidthList(RtlWidths()) + ")");
    }
    const std::string& trace = options_.trace_path;
    if (!trace.empty() && !EndsWith(trace, ".fst") && !EndsWith(trace, ".vcd")) {
      throw Error("--trace " + trace + ": expected a .fst or .vcd file");
    }
    if (options_.inject) CheckFaultBit(options_.fault, bits);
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
    j.window = options_.trace_window;
    if (trace.empty()) j.window.on = false;
    FaultReport report_local;
    if (options_.inject) {
      j.fault = &options_.fault;
      j.report = options_.fault_report ? options_.fault_report : &report_local;
      *j.report = FaultReport{};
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
    if (!trace.empty() || options_.inject) threads = 1;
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
        auto board = sim::MakeBoard(bits, flavour);
        if (!board) throw Error("rtl: no model of width " + std::to_string(bits));
        if (!trace.empty()) {
          board->OpenTrace(FstPathFor(trace));
          if (j.window.on) board->SetTraceGate(false);
        }
        if (options_.inject) {
          sim::Fault f = ToSimFault(options_.fault);
          // The driver's own writes before the first ray do not count.
          f.sample += board->samples();
          j.fault = &options_.fault;
          board->InjectFault(f);
        }
        sim::Board* raw = board.get();
        BoardDevice dev(std::move(board));
        const uint64_t cycles0 = dev.cycles();  // the reset's
        PciDriver drv(dev);
        drv.Probe(bits);
        drv.UploadTable(map);
        drv.SetRounding(p.datapath.rounding);
        std::vector<SampleRun> runs;
        uint64_t my_sent = 0;
        RowJob jt = j;
        jt.board = raw;
        for (;;) {
          const uint32_t v = next.fetch_add(1);
          if (v >= g.v1) break;
          my_sent += RenderRow(jt, drv, v, runs);
          const uint32_t d = done.fetch_add(1) + 1;
          if (report && p.progress && (d % 16 == 0 || d == rows)) {
            p.progress(static_cast<double>(d) / rows);
          }
        }
        if (jt.report && raw->fault_fired()) jt.report->cycle = raw->fault_cycle();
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
    if (!trace.empty()) FinishTrace(trace);
    if (p.progress) p.progress(1.0);

    res.stats.model_flavour = sim::FlavourName(flavour);
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = sent;
    res.stats.bus_writes = writes;
    res.stats.bus_reads = reads;
    res.stats.cycles = cycles;
    {
      // The paper board on the paper host (host/driver/bus_timing.h): each single
      // write and read with its PCI phases and host overhead, each strided
      // voxel with its cache misses, and the board's own wait states (the
      // clocks beyond one a transaction) at the board clock.
      const BusTiming t = BusTiming::Paper1998();
      const uint64_t transfers = writes + reads;
      const uint64_t waits = cycles > transfers ? cycles - transfers : 0;
      res.stats.modeled_seconds =
          writes * (t.pci.SingleWriteSeconds() + t.host.write_overhead_s) +
          reads * (t.pci.SingleReadSeconds() + t.host.read_overhead_s) +
          (g.dir.axis != 0 ? sent * t.host.strided_voxel_s : 0.0) +
          waits / t.board_clock_hz;
    }
    res.stats.seconds = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - start)
                            .count();
    return res;
  }

 private:
  RtlOptions options_;
};

}  // namespace

std::vector<int> RtlWidths() {
  std::vector<int> built = sim::BuiltWidths();
  const char* env = std::getenv("VRC_RTL_WIDTHS");
  if (!env) return built;
  // A comma list restricting the widths reported available, so that the
  // fallback for a missing model can be tested without rebuilding.
  std::vector<int> allowed;
  std::stringstream ss(env);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    try {
      size_t end = 0;
      const int b = std::stoi(item, &end);
      if (item.find_first_not_of(" \t", end) != std::string::npos) {
        throw std::invalid_argument(item);
      }
      allowed.push_back(b);
    } catch (const std::logic_error&) {
      throw Error("VRC_RTL_WIDTHS " + std::string(env) + ": '" + item +
                  "' is not a width");
    }
  }
  std::vector<int> out;
  for (int b : built) {
    if (std::find(allowed.begin(), allowed.end(), b) != allowed.end()) {
      out.push_back(b);
    }
  }
  return out;
}

bool RtlWidthAvailable(int bits) {
  const std::vector<int> w = RtlWidths();
  return std::find(w.begin(), w.end(), bits) != w.end();
}

std::unique_ptr<Renderer> MakeRtlRenderer(const RtlOptions& options) {
  if (options.core == "interleaved") return MakeRtlInterleavedRenderer(options);
  return std::make_unique<RtlRenderer>(options);
}

FaultSpec ParseFaultSpec(const std::string& s, const std::string& option) {
  const auto bad = [&](const std::string& why) {
    return Error(option + " '" + s + "': " + why +
                 " (expected KIND:REG:BIT@SAMPLE, e.g. flip:a:3@1000; KIND flip, "
                 "stuck0 or stuck1; REG a, r, g or b)");
  };
  const size_t c1 = s.find(':'), c2 = s.find(':', c1 + 1), at = s.find('@');
  if (c1 == std::string::npos || c2 == std::string::npos ||
      at == std::string::npos || at < c2) {
    throw bad("malformed");
  }
  FaultSpec f;
  const std::string kind = s.substr(0, c1), reg = s.substr(c1 + 1, c2 - c1 - 1);
  if (kind == "flip") {
    f.kind = FaultSpec::Kind::kFlip;
  } else if (kind == "stuck0") {
    f.kind = FaultSpec::Kind::kStuck0;
  } else if (kind == "stuck1") {
    f.kind = FaultSpec::Kind::kStuck1;
  } else {
    throw bad("unknown kind '" + kind + "'");
  }
  if (reg.size() != 1 || std::string("argb").find(reg[0]) == std::string::npos) {
    throw bad("unknown register '" + reg + "'");
  }
  f.reg = reg[0];
  const std::string bit = s.substr(c2 + 1, at - c2 - 1), sample = s.substr(at + 1);
  const auto digits = [](const std::string& x) {
    return !x.empty() && x.size() <= 18 &&
           x.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(bit) || std::stoi(bit) > kMaxBits) throw bad("bad bit '" + bit + "'");
  if (!digits(sample)) throw bad("bad sample '" + sample + "'");
  f.bit = std::stoi(bit);
  f.sample = std::stoull(sample);
  return f;
}

std::string FaultSpecString(const FaultSpec& f) {
  const char* kind = f.kind == FaultSpec::Kind::kFlip     ? "flip"
                     : f.kind == FaultSpec::Kind::kStuck0 ? "stuck0"
                                                          : "stuck1";
  return std::string(kind) + ":" + f.reg + ":" + std::to_string(f.bit) + "@" +
         std::to_string(f.sample);
}

FaultSpec RandomFault(uint64_t seed, int bits, uint64_t samples) {
  // splitmix64: the same fault for the same seed on every platform.
  uint64_t x = seed;
  const auto next = [&x]() {
    uint64_t z = (x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  FaultSpec f;
  f.kind = static_cast<FaultSpec::Kind>(next() % 3);
  f.reg = "argb"[next() % 4];
  f.bit = static_cast<int>(next() % static_cast<uint64_t>(std::max(1, bits - 2)));
  f.sample = samples ? next() % samples : 0;
  return f;
}

TraceWindow ParseTraceWindow(const std::string& s, const std::string& option) {
  unsigned u0, u1, v0, v1;
  char extra;
  if (std::sscanf(s.c_str(), "%u:%u,%u:%u%c", &u0, &u1, &v0, &v1, &extra) != 4 ||
      u0 > u1 || v0 > v1) {
    throw Error(option + " '" + s + "': expected u0:u1,v0:v1 with u0 <= u1, v0 <= v1");
  }
  TraceWindow w;
  w.on = true;
  w.u0 = u0;
  w.u1 = u1 + 1;
  w.v0 = v0;
  w.v1 = v1 + 1;
  return w;
}

std::vector<RaySample> ProbeRay(const Volume& vol, const MapTable& map,
                                const RenderParams& params, uint32_t u,
                                uint32_t v, const RtlOptions& options) {
  const RenderParams p = Validate(vol, map, params);
  const int bits = p.datapath.bits;
  if (!RtlWidthAvailable(bits)) {
    throw Error("--bits " + std::to_string(bits) +
                ": no RTL model of that width in this build (available: " +
                WidthList(RtlWidths()) + ")");
  }
  map.Check("map");
  const RayGeometry g(vol, p.dir, p.bbox);
  if (u < g.u0 || u >= g.u1 || v < g.v0 || v >= g.v1) {
    throw Error("pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                "): outside the render");
  }
  if (options.inject) CheckFaultBit(options.fault, bits);
  const std::string& trace = options.trace_path;
  if (!trace.empty() && !EndsWith(trace, ".fst") && !EndsWith(trace, ".vcd")) {
    throw Error("--trace " + trace + ": expected a .fst or .vcd file");
  }
  std::vector<RaySample> out;
  try {
    auto board = sim::MakeBoard(bits);
    if (!board) throw Error("rtl: no model of width " + std::to_string(bits));
    sim::Board* raw = board.get();
    BoardDevice dev(std::move(board));
    PciDriver drv(dev);
    drv.Probe(bits);
    drv.UploadTable(map);
    drv.SetRounding(p.datapath.rounding);
    if (!trace.empty()) raw->OpenTrace(FstPathFor(trace));
    drv.Clear();
    if (options.inject) {
      sim::Fault f = ToSimFault(options.fault);
      f.sample += raw->samples();
      raw->InjectFault(f);
    }
    const uint16_t* ray = vol.data() + g.FirstSample(u, v);
    const int64_t step = g.Step();
    const uint32_t n = g.samples_per_ray();
    out.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      RaySample r;
      r.index = i;
      r.voxel = ray[step * static_cast<int64_t>(i)];
      drv.WriteVoxel(r.voxel);
      r.cycle = raw->cycles() - 1;  // the cycle whose edge accepted it
      r.accum = drv.ReadAccum();
      out.push_back(r);
    }
    raw->CloseTrace();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("rtl: ") + e.what());
  }
  if (!trace.empty()) FinishTrace(trace);
  return out;
}

}  // namespace vrc::host
