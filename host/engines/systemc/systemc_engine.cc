// SPDX-License-Identifier: MIT
// The SystemC engine. One process-wide SystemC hierarchy (a kernel
// elaborates once per process): a host module with one TLM initiator socket
// per board, a board of each organisation and built width behind them. A
// render runs as a job on the host module's thread: Render() hands it over,
// sc_start() runs the kernel, the thread calls sc_pause() when done.
//
// Time: the driver is a loosely-timed initiator with a quantum keeper. Each
// transaction starts when the host can issue it (its CPU overhead after the
// previous one, or for a DMA burst when the host has the data ready) and ends
// when both the PCI cycles (host/driver/bus_timing.h) and the board's own side (the
// delay its b_transport annotates: RTL clocks, wait states included) are
// over. modeled_seconds is the span of the render's transactions.
#include "host/engines/systemc/systemc_engine.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "host/core/error.h"
#include "host/driver/pci_driver.h"
#include "rtl/vrc_pkg.h"
#include "sim/systemc/sc_board.h"

namespace vrc::host {

namespace {

using sc_core::sc_time;
using sc_core::SC_SEC;

// The registers of both boards the PCI driver does not name: control (in
// the view loop both boards share) and the improved board's (rtl/vrc_pkg.sv).
constexpr uint32_t kCtrl = rtl::kRegCtrlAddr;
constexpr uint32_t kImpStart = rtl::kImpRegStartAddr;
constexpr uint32_t kImpRayLen = rtl::kImpRegRayLenAddr;
constexpr uint32_t kImpVoxel1 = rtl::kImpRegVoxel1Addr;
constexpr uint32_t kImpFifo = rtl::kImpFifo;
constexpr uint32_t kImpWindowA = rtl::kImpWindowA;
constexpr uint32_t kImpWindowB = rtl::kImpWindowB;
constexpr uint32_t kImpPixels = 32768;  // bank B: 4 words a pixel

double g_last_upload_seconds = 0;

class Session : public sc_core::sc_module {
 public:
  using Socket = tlm_utils::simple_initiator_socket<Session>;
  struct Slot {
    BoardKind kind;
    int bits;
    std::unique_ptr<sim::ScBoard> board;
    std::unique_ptr<Socket> socket;
    std::vector<uint32_t> table;  // what the board's SRAM holds
    bool dirty = false;           // a render failed half-way: reset first
  };

  SC_HAS_PROCESS(Session);
  explicit Session(const sc_core::sc_module_name& name) : sc_module(name) {
    for (int w : sim::ScBuiltWidths()) {
      for (BoardKind k : {BoardKind::kPaper, BoardKind::kImproved}) {
        Slot s;
        s.kind = k;
        s.bits = w;
        const std::string tag = std::string(BoardName(k)) + "_b" + std::to_string(w);
        s.board = sim::MakeScBoard(k == BoardKind::kPaper ? sim::BoardOrg::kPaper
                                                          : sim::BoardOrg::kImproved,
                                   w, "board_" + tag, 100e6 / 3);
        s.socket = std::make_unique<Socket>(("pci_" + tag).c_str());
        s.socket->bind(s.board->pci);
        slots_.push_back(std::move(s));
      }
    }
    SC_THREAD(Run);
  }

  static Session& Get() {
    static Session* session = [] {
      // SystemC prints a banner on stdout unless told not to; --json owns it.
      setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", 1);
      tlm_utils::tlm_quantumkeeper::set_global_quantum(sc_time(1, sc_core::SC_MS));
      return new Session("vrc_host");
    }();
    return *session;
  }

  Slot* Find(BoardKind k, int bits) {
    for (Slot& s : slots_) {
      if (s.kind == k && s.bits == bits) return &s;
    }
    return nullptr;
  }

  // Runs `job` on the host thread, inside the simulation.
  void Execute(std::function<void()> job) {
    if (!started_) {
      // Initialisation: the host thread reaches its wait, the models settle.
      sc_core::sc_start(sc_core::SC_ZERO_TIME);
      started_ = true;
    }
    job_ = std::move(job);
    error_ = nullptr;
    ran_ = false;
    go_.notify(sc_core::SC_ZERO_TIME);
    sc_core::sc_start();
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    if (!ran_) throw std::runtime_error("systemc engine: the kernel did not run the render");
  }

 private:
  void Run() {
    for (;;) {
      wait(go_);
      ran_ = true;
      try {
        job_();
      } catch (...) {
        error_ = std::current_exception();
      }
      sc_core::sc_pause();
    }
  }

  std::vector<Slot> slots_;
  std::function<void()> job_;
  std::exception_ptr error_;
  sc_core::sc_event go_;
  bool started_ = false, ran_ = false;
};

// The host driver: 32-bit transactions through the initiator socket, each
// charged with the bus timing model.
class Driver {
 public:
  Driver(Session::Socket& socket, const BusTiming& t)
      : socket_(socket),
        t_(t),
        write_host_(t.host.write_overhead_s, SC_SEC),
        read_host_(t.host.read_overhead_s, SC_SEC),
        burst_host_(t.host.burst_overhead_s, SC_SEC),
        write_bus_(t.pci.SingleWriteSeconds(), SC_SEC),
        read_bus_(t.pci.SingleReadSeconds(), SC_SEC) {
    qk_.reset();
    gp_.set_byte_enable_ptr(nullptr);
    gp_.set_dmi_allowed(false);
  }

  sc_time Now() const { return sc_core::sc_time_stamp() + qk_.get_local_time(); }

  // A programmed single write by the CPU; `extra` is host time before it.
  void Write(uint32_t addr, uint32_t v, const sc_time& extra = sc_core::SC_ZERO_TIME) {
    Transact(tlm::TLM_WRITE_COMMAND, addr, &v, 1, write_bus_, Now() + write_host_ + extra);
    ++writes_;
  }

  uint32_t Read(uint32_t addr) {
    uint32_t v = 0;
    Transact(tlm::TLM_READ_COMMAND, addr, &v, 1, read_bus_, Now() + read_host_);
    ++reads_;
    return v;
  }

  // A burst of `words` words, issued no earlier than `earliest`.
  void Burst(tlm::tlm_command cmd, uint32_t addr, uint32_t* data, unsigned words,
             const sc_time& earliest) {
    Transact(cmd, addr, data, words, sc_time(t_.pci.BurstSeconds(words), SC_SEC),
             earliest);
    (cmd == tlm::TLM_WRITE_COMMAND ? writes_ : reads_) += words;
  }

  const BusTiming& timing() const { return t_; }
  const sc_time& burst_host() const { return burst_host_; }
  const sc_time& write_host() const { return write_host_; }
  uint64_t writes() const { return writes_; }
  uint64_t reads() const { return reads_; }

 private:
  void Transact(tlm::tlm_command cmd, uint32_t addr, uint32_t* data, unsigned words,
                const sc_time& bus, const sc_time& earliest) {
    const sc_time now = Now();
    const sc_time start = earliest > now ? earliest : now;
    const sc_time stamp = sc_core::sc_time_stamp();
    sc_time delay = start - stamp;
    gp_.set_command(cmd);
    gp_.set_address(addr);
    gp_.set_data_ptr(reinterpret_cast<unsigned char*>(data));
    gp_.set_data_length(words * 4);
    gp_.set_streaming_width(words * 4);
    gp_.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    socket_->b_transport(gp_, delay);
    if (gp_.is_response_error()) {
      throw std::runtime_error("systemc board: " + gp_.get_response_string() +
                               " at address " + std::to_string(addr));
    }
    const sc_time board_end = stamp + delay;
    const sc_time bus_end = start + bus;
    const sc_time end = board_end > bus_end ? board_end : bus_end;
    qk_.set(end - stamp);
    if (qk_.need_sync()) qk_.sync();
  }

  Session::Socket& socket_;
  const BusTiming& t_;
  const sc_time write_host_, read_host_, burst_host_, write_bus_, read_bus_;
  tlm_utils::tlm_quantumkeeper qk_;
  tlm::tlm_generic_payload gp_;
  uint64_t writes_ = 0, reads_ = 0;
};

// The board behind the TLM socket as the PCI driver's device: the 1998
// board's programmed writes and reads go through the one PciDriver
// (host/driver/pci_driver.h), as the rtl engine's do, each a transaction
// of `d` charged with the bus timing. `voxel_host` is the host's time
// before each voxel write (gathering a strided ray); the improved board's
// DMA bursts have no PciDriver operation and stay on Driver.
class TlmDevice final : public PciDevice {
 public:
  TlmDevice(Driver& d, const sim::ScBoard& board) : d_(d), board_(board) {}
  void Write32(uint32_t offset, uint32_t data) override { d_.Write(offset, data); }
  uint32_t Read32(uint32_t offset) override { return d_.Read(offset); }
  void WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                       ptrdiff_t stride) override {
    for (size_t i = 0; i < n; ++i, data += stride) d_.Write(offset, *data, voxel_host);
  }
  uint64_t cycles() const override { return board_.cycles(); }
  sc_time voxel_host = sc_core::SC_ZERO_TIME;

 private:
  Driver& d_;
  const sim::ScBoard& board_;
};

// The four accumulators of the 1998 board: one packed read at 8 bits, two
// full-width reads otherwise.
Accum ReadPaperAccum(PciDriver& drv, bool packed) {
  if (!packed) return drv.ReadAccum();
  const uint32_t w = drv.ReadAccumPacked();
  return Accum{(w >> 16) & 0xff, (w >> 8) & 0xff, w & 0xff, w >> 24};
}

class SystemcRenderer : public Renderer {
 public:
  explicit SystemcRenderer(const SystemcOptions& o) : o_(o) {}
  std::string name() const override { return "systemc"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    if (p.shaded()) {
      throw UsageError(std::string(p.shade->shade ? "--shade" : "--gradient-opacity") +
                       ": the SystemC boards have no shading stage (the rtl engine's "
                       "--core improved has)");
    }
    if (p.mode != RenderMode::kComposite) {
      throw UsageError(std::string("--mode ") + RenderModeName(p.mode) +
                       ": not on the SystemC boards (the software and rtl engines have it)");
    }
    // One SystemC kernel a process: its renders take turns (the viewer's
    // jobs, vrc regress's threads).
    static std::mutex kernel;
    std::lock_guard<std::mutex> lock(kernel);
    Session& session = Session::Get();
    Session::Slot* slot = session.Find(o_.board, p.datapath.bits);
    if (!slot) {
      std::string built;
      for (int w : SystemcWidths()) built += (built.empty() ? "" : ", ") + std::to_string(w);
      throw Error("--engine systemc: no SystemC board is built for --bits " +
                  std::to_string(p.datapath.bits) + " (built: " + built + ")");
    }
    RenderResult res;
    res.engine = name();
    const auto start = std::chrono::steady_clock::now();
    session.Execute([&] {
      if (slot->dirty) slot->board->Reset();
      slot->dirty = true;
      slot->board->set_clock_hz(o_.timing.board_clock_hz);
      Driver d(*slot->socket, o_.timing);
      const uint64_t cycles0 = slot->board->cycles();
      Upload(d, *slot, map);
      const uint64_t writes0 = d.writes(), reads0 = d.reads();
      const sc_time t0 = d.Now();
      if (p.view) {
        RenderView(d, *slot->board, vol, map, p, res);
      } else if (o_.board == BoardKind::kPaper) {
        RenderPaper(d, *slot->board, vol, p, res);
      } else {
        RenderImproved(d, vol, p, res);
      }
      res.stats.modeled_seconds = (d.Now() - t0).to_seconds();
      res.stats.bus_writes = d.writes() - writes0;
      res.stats.bus_reads = d.reads() - reads0;
      res.stats.cycles = slot->board->cycles() - cycles0;
      slot->dirty = false;
    });
    res.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  }

 private:
  void Upload(Driver& d, Session::Slot& slot, const MapTable& map) {
    g_last_upload_seconds = 0;
    if (slot.table == map.entries()) return;
    slot.table.clear();
    const sc_time t0 = d.Now();
    const uint32_t n = map.size();
    if (slot.kind == BoardKind::kPaper) {
      // The 1998 driver: one programmed write an entry, across both banks.
      TlmDevice dev(d, *slot.board);
      PciDriver(dev).UploadTable(map);
    } else {
      std::vector<uint32_t> buf;
      const uint32_t max = static_cast<uint32_t>(d.timing().pci.max_burst_words);
      for (uint32_t e = 0; e < n; e += max) {
        const uint32_t k = std::min(max, n - e);
        buf.assign(map.entries().begin() + e, map.entries().begin() + e + k);
        d.Burst(tlm::TLM_WRITE_COMMAND, kImpWindowA + 4 * e, buf.data(), k,
                d.Now() + d.burst_host());
      }
    }
    slot.table = map.entries();
    g_last_upload_seconds = (d.Now() - t0).to_seconds();
  }

  static void Progress(const RenderParams& p, uint32_t done, uint32_t rows) {
    if (p.progress && (done % 8 == 0 || done == rows)) {
      p.progress(static_cast<double>(done) / rows);
    }
  }

  void RenderPaper(Driver& d, const sim::ScBoard& board, const Volume& vol,
                   const RenderParams& p, RenderResult& res) {
    const RayGeometry g(vol, p.dir, p.bbox);
    res.accum = AccumImage(g.width, g.height, p.datapath.bits);
    TlmDevice dev(d, board);
    PciDriver drv(dev);
    drv.SetRounding(p.datapath.rounding);
    dev.voxel_host = sc_time(g.dir.axis != 0 ? o_.timing.host.strided_voxel_s : 0.0, SC_SEC);
    const uint32_t n = g.samples_per_ray();
    const int64_t step = g.Step();
    const uint16_t* vox = vol.data();
    const bool packed = p.datapath.bits == 8;
    for (uint32_t v = g.v0; v < g.v1; ++v) {
      for (uint32_t u = g.u0; u < g.u1; ++u) {
        drv.Clear();
        drv.WriteVoxels(vox + g.FirstSample(u, v), n, step);
        res.accum.set(u, v, ReadPaperAccum(drv, packed));
      }
      Progress(p, v - g.v0 + 1, g.v1 - g.v0);
    }
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = g.samples_total();
  }

  void RenderImproved(Driver& d, const Volume& vol, const RenderParams& p,
                      RenderResult& res) {
    const RayGeometry g(vol, p.dir, p.bbox);
    res.accum = AccumImage(g.width, g.height, p.datapath.bits);
    const uint32_t n = g.samples_per_ray();
    const int64_t step = g.Step();
    const uint16_t* vox = vol.data();
    const uint32_t w = g.u1 - g.u0;
    const uint32_t band_rows = std::max<uint32_t>(1, kImpPixels / w);
    const uint32_t max = static_cast<uint32_t>(d.timing().pci.max_burst_words);
    // Rays along x are contiguous: the DMA reads them where they lie. Along
    // y or z the host gathers them into a buffer first, one burst ahead.
    const sc_time gather(g.dir.axis != 0 ? o_.timing.host.strided_voxel_s : 0.0, SC_SEC);
    d.Write(kCtrl, p.datapath.rounding == Rounding::kNearest ? 1 : 0);
    d.Write(kImpRayLen, n);
    std::vector<uint32_t> buf(max);
    for (uint32_t vb = g.v0; vb < g.v1; vb += band_rows) {
      const uint32_t ve = std::min(g.v1, vb + band_rows);
      d.Write(kImpStart, 0);
      sc_time host = d.Now();
      sc_time last_burst = host;
      unsigned words = 0, voxels_in_buf = 0;
      bool half = false;
      auto flush = [&] {
        if (words == 0) return;
        host = std::max(host, last_burst) + gather * static_cast<double>(voxels_in_buf) +
               d.burst_host();
        last_burst = std::max(d.Now(), host);
        d.Burst(tlm::TLM_WRITE_COMMAND, kImpFifo, buf.data(), words, host);
        words = 0;
        voxels_in_buf = 0;
      };
      for (uint32_t v = vb; v < ve; ++v) {
        for (uint32_t u = g.u0; u < g.u1; ++u) {
          const uint16_t* s = vox + g.FirstSample(u, v);
          for (uint32_t i = 0; i < n; ++i, s += step) {
            ++voxels_in_buf;
            if (!half) {
              buf[words] = *s;
              half = true;
              continue;
            }
            buf[words++] |= uint32_t{*s} << 16;
            half = false;
            if (words == max) flush();
          }
        }
        Progress(p, v - g.v0 + 1, g.v1 - g.v0);
      }
      if (half) {
        const uint32_t tail = buf[words] & 0xffff;
        flush();
        const sc_time now = d.Now();
        d.Write(kImpVoxel1, tail, host > now ? host - now : sc_core::SC_ZERO_TIME);
      } else {
        flush();
      }
      // The image of the band, in one burst (split at the bridge's limit).
      const uint32_t pixels = (ve - vb) * w;
      std::vector<uint32_t> image(uint64_t{pixels} * 2);
      for (uint32_t i = 0; i < pixels * 2; i += max) {
        const uint32_t k = std::min(max, pixels * 2 - i);
        d.Burst(tlm::TLM_READ_COMMAND, kImpWindowB + 4 * i, image.data() + i, k,
                d.Now() + d.burst_host());
      }
      for (uint32_t i = 0; i < pixels; ++i) {
        const uint32_t rg = image[2 * i], ba = image[2 * i + 1];
        res.accum.set(g.u0 + i % w, vb + i / w,
                      Accum{rg >> 16, rg & 0xffff, ba >> 16, ba & 0xffff});
      }
    }
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = g.samples_total();
  }

  // Any view direction: the host resamples each ray (ViewRays, every
  // inside sample: this engine does not skip) and sends the samples as
  // voxels. The paper board takes them one write each; the improved one in
  // bands of consecutive pixels (row-major) whose rays have the same number
  // of samples, since its ray length is one a band.
  void RenderView(Driver& d, const sim::ScBoard& board, const Volume& vol, const MapTable& map,
                  const RenderParams& params, RenderResult& res) {
    RenderParams p = params;
    p.skip = false;
    const ViewSetup view = MakeViewSetup(vol, map, p);
    const ViewGeometry& geo = *view.geo;
    res.accum = AccumImage(geo.width(), geo.height(), p.datapath.bits);
    d.Write(kCtrl, p.datapath.rounding == Rounding::kNearest ? 1 : 0);
    const sc_time gather(o_.timing.host.strided_voxel_s, SC_SEC);
    const uint64_t pixels = geo.pixels();
    std::vector<uint16_t> ray, band;
    uint64_t sent = 0;
    TlmDevice dev(d, board);
    PciDriver drv(dev);
    dev.voxel_host = gather;
    for (uint64_t q = 0; q < pixels;) {
      const uint32_t i = static_cast<uint32_t>(q % geo.width());
      const uint32_t j = static_cast<uint32_t>(q / geo.width());
      view.rays->Samples(i, j, &ray);
      if (ray.empty()) {
        ++q;
        continue;  // no sample: the accumulators stay cleared
      }
      sent += ray.size();
      if (o_.board == BoardKind::kPaper) {
        drv.Clear();
        drv.WriteVoxels(ray.data(), ray.size(), 1);
        res.accum.set(i, j, ReadPaperAccum(drv, p.datapath.bits == 8));
        ++q;
      } else {
        // The band: this pixel and those after it with as many samples.
        const uint64_t first = q;
        const size_t len = ray.size();
        band = ray;
        for (++q; q < pixels && q - first < kImpPixels; ++q) {
          view.rays->Samples(static_cast<uint32_t>(q % geo.width()),
                             static_cast<uint32_t>(q / geo.width()), &ray);
          if (ray.size() != len) break;
          band.insert(band.end(), ray.begin(), ray.end());
          sent += len;
        }
        const std::vector<uint32_t> image =
            SendImprovedBand(d, band, static_cast<uint32_t>(len), gather);
        for (uint64_t x = 0; x < q - first; ++x) {
          const uint32_t rg = image[2 * x], ba = image[2 * x + 1];
          res.accum.set(static_cast<uint32_t>((first + x) % geo.width()),
                        static_cast<uint32_t>((first + x) / geo.width()),
                        Accum{rg >> 16, rg & 0xffff, ba >> 16, ba & 0xffff});
        }
      }
      if (p.progress && j != static_cast<uint32_t>(q / geo.width())) {
        Progress(p, static_cast<uint32_t>(q / geo.width()), geo.height());
      }
    }
    view.FillStats(&res.stats);
    res.stats.samples_visited = sent;
  }

  // One band of the improved board: rays of `len` samples each, back to
  // back in `samples`, streamed in bursts two samples a word; returns the
  // band's image (two words a pixel).
  std::vector<uint32_t> SendImprovedBand(Driver& d, const std::vector<uint16_t>& samples,
                                         uint32_t len, sc_time gather) {
    const uint32_t max = static_cast<uint32_t>(d.timing().pci.max_burst_words);
    d.Write(kImpRayLen, len);
    d.Write(kImpStart, 0);
    sc_time host = d.Now();
    std::vector<uint32_t> buf;
    const size_t n = samples.size();
    for (size_t at = 0; at + 1 < n;) {
      buf.clear();
      size_t k = at;
      for (; k + 1 < n && buf.size() < max; k += 2) {
        buf.push_back(uint32_t{samples[k]} | uint32_t{samples[k + 1]} << 16);
      }
      host = std::max(host, d.Now()) + gather * static_cast<double>(k - at) + d.burst_host();
      d.Burst(tlm::TLM_WRITE_COMMAND, kImpFifo, buf.data(), static_cast<unsigned>(buf.size()),
              host);
      at = k;
    }
    if (n % 2 == 1) {
      const sc_time now = d.Now();
      d.Write(kImpVoxel1, samples[n - 1], host > now ? host - now : sc_core::SC_ZERO_TIME);
    }
    const uint32_t words = static_cast<uint32_t>(n / len) * 2;
    std::vector<uint32_t> image(words);
    for (uint32_t i = 0; i < words; i += max) {
      const uint32_t k = std::min(max, words - i);
      d.Burst(tlm::TLM_READ_COMMAND, kImpWindowB + 4 * i, image.data() + i, k,
              d.Now() + d.burst_host());
    }
    return image;
  }

  SystemcOptions o_;
};

}  // namespace

BoardKind ParseBoard(const std::string& s, const std::string& option) {
  if (s == "paper") return BoardKind::kPaper;
  if (s == "improved") return BoardKind::kImproved;
  throw Error(option + " '" + s + "': expected paper or improved");
}

const char* BoardName(BoardKind b) {
  return b == BoardKind::kPaper ? "paper" : "improved";
}

std::vector<int> SystemcWidths() { return sim::ScBuiltWidths(); }

bool SystemcWidthAvailable(int bits) {
  const std::vector<int> w = SystemcWidths();
  return std::find(w.begin(), w.end(), bits) != w.end();
}

std::unique_ptr<Renderer> MakeSystemcRenderer(const SystemcOptions& options) {
  return std::make_unique<SystemcRenderer>(options);
}

double LastUploadModeledSeconds() { return g_last_upload_seconds; }

}  // namespace vrc::host
