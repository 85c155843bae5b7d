// The hardware engine: every ray becomes bus transactions on the simulated
// board, exactly as the 1998 driver sent them: clear, one write a voxel in
// visiting order, two reads for the accumulators. With skipping on, the
// driver leaves out what DATAPATH.md shows is exact to leave out: the
// samples of blocks the map makes empty (host/empty_space.h) and whatever
// follows A = ONE, which it learns by reading A every kStopCheck samples.
// Rows are shared between threads, one board (its own Verilated model and
// context) a thread.
#include "host/rtl_engine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "host/empty_space.h"
#include "host/error.h"
#include "host/pci_driver.h"
#include "host/rtl_il_engine.h"
#include "sim/board.h"

namespace vrc::host {

namespace {

// Samples sent between two reads of A when a ray may stop early.
constexpr uint32_t kStopCheck = 32;

// The simulated board as a PCI target.
class BoardDevice final : public PciDevice {
 public:
  explicit BoardDevice(std::unique_ptr<sim::Board> board)
      : board_(std::move(board)) {}
  void Write32(uint32_t offset, uint32_t data) override {
    board_->Write(offset, data);
  }
  uint32_t Read32(uint32_t offset) override { return board_->Read(offset); }
  void WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                       ptrdiff_t stride) override {
    board_->WriteVoxels(offset, data, n, stride);
  }
  uint64_t cycles() const override { return board_->cycles(); }
  sim::Board& board() { return *board_; }

 private:
  std::unique_ptr<sim::Board> board_;
};

std::string WidthList(const std::vector<int>& w) {
  std::string s;
  for (int b : w) s += (s.empty() ? "" : ", ") + std::to_string(b);
  return s.empty() ? "none" : s;
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() &&
         s.compare(s.size() - end.size(), end.size(), end) == 0;
}

struct RowJob {
  const RayGeometry* g = nullptr;
  const uint16_t* vox = nullptr;
  const EmptySpace* empty = nullptr;
  uint32_t stop = 0;  // read A every kStopCheck samples, stop at A >= stop
  bool check_stop = false;
  AccumImage* out = nullptr;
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
    drv.Clear();
    bool stopped = false;
    for (const SampleRun& r : runs) {
      for (uint32_t i = r.begin; i < r.end && !stopped;) {
        const uint32_t n = j.check_stop ? std::min(r.end - i, kStopCheck)
                                        : r.end - i;
        drv.WriteVoxels(ray + step * static_cast<int64_t>(i), n, step);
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
    if (!options_.trace_path.empty() && !EndsWith(options_.trace_path, ".fst")) {
      throw Error("--trace " + options_.trace_path +
                  ": only FST tracing is compiled in (use a .fst file)");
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
    if (!options_.trace_path.empty()) threads = 1;  // one waveform

    std::atomic<uint32_t> next{g.v0};
    std::atomic<uint32_t> done{0};
    std::atomic<uint64_t> sent{0}, writes{0}, reads{0}, cycles{0};
    std::mutex error_mu;
    std::exception_ptr error;
    auto worker = [&](bool report) {
      try {
        auto board = sim::MakeBoard(bits);
        if (!board) throw Error("rtl: no model of width " + std::to_string(bits));
        if (!options_.trace_path.empty()) {
          board->OpenTrace(options_.trace_path);
        }
        BoardDevice dev(std::move(board));
        const uint64_t cycles0 = dev.cycles();  // the reset's
        PciDriver drv(dev);
        drv.Probe(bits);
        drv.UploadTable(map);
        drv.SetRounding(p.datapath.rounding);
        std::vector<SampleRun> runs;
        uint64_t my_sent = 0;
        for (;;) {
          const uint32_t v = next.fetch_add(1);
          if (v >= g.v1) break;
          my_sent += RenderRow(j, drv, v, runs);
          const uint32_t d = done.fetch_add(1) + 1;
          if (report && p.progress && (d % 16 == 0 || d == rows)) {
            p.progress(static_cast<double>(d) / rows);
          }
        }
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

}  // namespace vrc::host
