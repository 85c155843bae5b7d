// SPDX-License-Identifier: MIT
// The ray-casting pipeline's FPGA build (rtl/fpga/vrc_rc_fpga_up5k.sv,
// vrc_rc_fpga_pipe.sv, vrc_rc_fpga_table.sv) simulated through its pins
// only: a Verilated vrc_rc_fpga_cov_top (the UP5K wrapper at Part 0, 1 and
// 2, the iCE40 primitives' stand-ins of vrc_ice40_sim.sv) clocked by its
// oscillator's clock, each part driven by SPI frames (docs/FPGA.md, mode 0,
// eight clocks a bit) and parts 0 and 1 answered by the SDRAM chip model
// and checker (sim/sdram/sdram.h) at the pipeline's 24 MHz. Every value read
// back is checked against host/core:
//
//   Part 0 (the whole pipeline): random volumes loaded by burst writes in
//   brick order (host/core/volume_layout.h PackBricks; only the bricks that
//   are not all zero, the chip reads the rest as 0), the map table's used
//   entries, the occupancy map (OccupancyWords of the map), then frames at
//   oblique views, both roundings: every pixel's four accumulators bit for
//   bit against ViewRays' samples (all of them, skipped or not) composited
//   by host::Datapath; the pixel count; the cache's hit, miss and burst
//   counters against host::VoxelCacheModel fed the beats the pipeline hands
//   the cache; the table error of values past 2^15 (and its clear); no
//   cache, SDRAM or write-pending flag left.
//   Part 1 (the back end): the same, the beats written by the host
//   (BEAT_CELL, BEAT: a ray's inside samples, its end, one outside beat).
//   Part 2 (the front end): the signature of the beats, against the same
//   fold of ViewGeometry's beats.
// Also: the identification register (at addresses whose ignored bits are
// set too), the write-only registers reading 0, ROUND's read-back, the
// SDRAM error of a misaligned burst and its clear, the cache error of a
// cell past the volume (part 1, last), the forwarded SDRAM clock (SB_IO DDR:
// the inverted clock) at every edge and part 2's idle SDRAM pins.
//
// Usage: rc_fpga_sim [COVERAGE.dat]  (VRC_SEED: the volumes, tables and random
// views; COVERAGE.dat only in make coverage's model, built with coverage)
// Exit 0 when everything agrees; 1, naming the first difference, otherwise.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "Vrc_fpga_cov.h"
#include "host/core/datapath.h"
#include "host/core/empty_space.h"
#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/volume.h"
#include "host/core/volume_layout.h"
#include "host/core/voxel_cache.h"
#include "sim/sdram/sdram.h"
#include "verilated.h"
#if VM_COVERAGE
#include "verilated_cov.h"
#endif

#ifndef VRC_COV_BITS
#define VRC_COV_BITS 12
#endif

namespace {

using vrc::host::Accum;
using vrc::host::Q16Point;
constexpr int kBits = VRC_COV_BITS;
constexpr int kTableBits = 15, kOb = 4;
// Register indices (vrc_rc_fpga_pipe.sv's header) and regions.
enum Reg : uint32_t {
  kCtrl = 0, kRound = 1, kBasis = 2, kBeatCell = 2, kBeat = 3, kRange = 11, kW = 15, kH = 16,
  kBox = 17, kDim = 20, kBase = 23, kWaddr = 24, kPixRG = 25, kPixBA = 26, kHits = 27,
  kMisses = 28, kBursts = 29, kPixels = 30, kId = 31
};
constexpr uint32_t kTable = 1u << 18, kOcc = 2u << 18, kWbuf = 3u << 18;
enum Status : uint32_t {
  kBusy = 1, kPixReady = 2, kTableErr = 4, kCacheErr = 8, kInitDone = 16, kSdErr = 32,
  kOpaque = 128, kWrPending = 256
};

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error(what);
}
std::string Hex(uint64_t v) {
  char s[24];
  std::snprintf(s, sizeof s, "0x%llx", static_cast<unsigned long long>(v));
  return s;
}
void Expect(const std::string& what, uint64_t got, uint64_t want) {
  Check(got == want, what + ": read " + Hex(got) + ", expected " + Hex(want));
}

// The model, its clock and the two SDRAM chips (parts 0 and 1).
class Bench {
 public:
  Bench() : ctx_(std::make_unique<VerilatedContext>()) {
    top_ = std::make_unique<Vrc_fpga_cov>(ctx_.get(), "vrc");
    vrc::sim::SdramTiming t;
    t.tck_ns = 1e3 / 24.0;  // ClkPeriodPs = 41667
    for (auto& c : chip_) c = std::make_unique<vrc::sim::SdramChip>(t);
    top_->spi_cs_ni = 7;
    top_->spi_sck_i = 0;
    top_->spi_mosi_i = 0;
    top_->clk_i = 0;
    top_->eval();
    Clocks(300);  // the wrapper's power-on reset: 255 clocks
  }
  ~Bench() { top_->final(); }
  VerilatedContext& ctx() { return *ctx_; }
  Vrc_fpga_cov& top() { return *top_; }
  uint64_t cycles() const { return cycles_; }
  const vrc::sim::SdramChip& chip(int p) const { return *chip_[p]; }

  void Clocks(uint64_t n) {
    for (uint64_t i = 0; i < n; ++i) Clock();
  }

  // One SPI frame to part p: `out` MSB first from bit 55, `sent` bits, then
  // `extra` zero bits; returns the last 32 bits on MISO.
  uint64_t Frame(int p, uint64_t out, int sent, int extra) {
    const uint32_t bit = 1u << p;
    top_->spi_cs_ni &= ~bit;
    Clocks(4);
    uint64_t in = 0;
    for (int i = 0; i < sent + extra; ++i) {
      const bool b = i < sent && ((out >> (55 - i)) & 1);
      top_->spi_mosi_i = (top_->spi_mosi_i & ~bit) | (b ? bit : 0);
      Clocks(4);
      top_->spi_sck_i |= bit;
      in = in << 1 | ((top_->spi_miso_o >> p) & 1);
      Clocks(4);
      top_->spi_sck_i &= ~bit;
    }
    Clocks(4);
    top_->spi_cs_ni |= bit;
    Clocks(36);
    return in & 0xffffffffu;
  }
  void Write(int p, uint32_t addr, uint32_t data) {
    Frame(p, uint64_t{1} << 55 | uint64_t{addr & 0xfffff} << 32 | data, 56, 0);
  }
  uint32_t Read(int p, uint32_t addr) {
    return static_cast<uint32_t>(Frame(p, uint64_t{addr & 0xfffff} << 32, 24, 40));
  }
  void WriteReg(int p, uint32_t idx, uint32_t v) { Write(p, idx * 4, v); }
  uint32_t ReadReg(int p, uint32_t idx) { return Read(p, idx * 4); }

 private:
  vrc::sim::SdramPins Pins(int p) const {
    const auto& m = *top_;
    vrc::sim::SdramPins s;
    s.cke = (m.sdram_cke_o >> p) & 1;
    s.cs_n = (m.sdram_cs_no >> p) & 1;
    s.ras_n = (m.sdram_ras_no >> p) & 1;
    s.cas_n = (m.sdram_cas_no >> p) & 1;
    s.we_n = (m.sdram_we_no >> p) & 1;
    s.ba = static_cast<uint8_t>((m.sdram_ba_o >> (2 * p)) & 3);
    s.a = static_cast<uint16_t>((m.sdram_a_o >> (13 * p)) & 0x1fff);
    s.dqm = static_cast<uint8_t>((m.sdram_dqm_o >> (2 * p)) & 3);
    s.dq = static_cast<uint16_t>(m.sdram_dq_o >> (16 * p));
    s.dq_oe = (m.sdram_dq_oe_o >> p) & 1;
    return s;
  }
  // A rising edge: the chips sample the pins the FPGA drove before it and
  // drive their read data for the next; the SDRAM clock (SB_IO DDR, D_OUT_0
  // = 0 while the clock is high, D_OUT_1 = 1 while low) must be its inverse.
  void Clock() {
    vrc::sim::SdramPins pins[2] = {Pins(0), Pins(1)};
    uint64_t dq = 0;
    uint32_t oe = 0;
    for (int p = 0; p < 2; ++p) {
      if (chip_[p]->dq_oe()) {
        dq |= uint64_t{chip_[p]->dq()} << (16 * p);
        oe |= 1u << p;
      }
    }
    top_->sdram_dq_i = dq;
    top_->sdram_dq_oe_i = oe;
    top_->clk_i = 1;
    top_->eval();
    // The chips see the pins from the first clock of the power-on reset on,
    // which gives the controller's registers their reset values (before it
    // they hold the model's initial zeros; on the board the FPGA's pins float
    // until its configuration is done).
    if (cycles_ > 0) {
      for (int p = 0; p < 2; ++p) chip_[p]->Clock(pins[p]);
    }
    if (cycles_ > 2) Expect("SDRAM clock while clk is high", top_->sdram_clk_o, 0);
    // Part 2 (the front end) keeps its SDRAM pins idle: CKE low, no command.
    Expect("part 2's SDRAM pins", (top_->sdram_ras_no >> 2 & 1) & (top_->sdram_cas_no >> 2 & 1) &
                                      (top_->sdram_we_no >> 2 & 1), 1);
    ctx_->timeInc(1);
    top_->clk_i = 0;
    top_->eval();
    if (cycles_ > 2) Expect("SDRAM clock while clk is low", top_->sdram_clk_o, 7);
    ctx_->timeInc(1);
    ++cycles_;
  }

  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<Vrc_fpga_cov> top_;
  std::array<std::unique_ptr<vrc::sim::SdramChip>, 2> chip_;
  uint64_t cycles_ = 0;
};

// A volume with its map table (2^15 entries; the 16-bit volume's value v
// reads entry v mod 2^15, as the pipeline's table does), occupancy map and
// layout.
struct Scene {
  vrc::host::Volume vol;
  std::vector<uint32_t> table;  // 2^15 entries
  uint32_t lo = 0, hi = 0;      // the values the volume holds (and so its samples)
  vrc::host::BrickLayout layout;
  std::vector<uint16_t> occ;
};

// Voxels in [lo, hi] inside `blob` (x0, y0, z0, x1, y1, z1, half open), 0
// elsewhere; entries of the values in [lo, hi] random, a quarter of them
// transparent, some opaque; entry 0 transparent (the empty space).
Scene MakeScene(std::mt19937& rng, std::array<uint32_t, 3> dims, std::array<uint32_t, 6> blob,
                uint32_t lo, uint32_t hi, uint64_t base) {
  Scene s{vrc::host::Volume(dims[0], dims[1], dims[2], 16), std::vector<uint32_t>(1u << 15, 0),
          lo, hi, {}, {}};
  std::uniform_int_distribution<uint32_t> val(lo, hi), byte(0, 255), pick(0, 7);
  for (uint32_t z = blob[2]; z < blob[5]; ++z)
    for (uint32_t y = blob[1]; y < blob[4]; ++y)
      for (uint32_t x = blob[0]; x < blob[3]; ++x) s.vol.at(x, y, z) = static_cast<uint16_t>(val(rng));
  const bool full = blob[0] == 0 && blob[1] == 0 && blob[2] == 0 && blob[3] == dims[0] &&
                    blob[4] == dims[1] && blob[5] == dims[2];
  if (!full) s.lo = 0;  // the empty space's zeros
  for (uint32_t v = s.lo; v <= hi; ++v) {
    const uint32_t k = pick(rng);
    const uint32_t a = k < 2 ? 0 : k == 7 ? 128 : byte(rng) % 129;
    s.table[v & 0x7fff] = vrc::host::PackEntry(byte(rng), byte(rng), byte(rng), a);
  }
  s.table[0] = 0;
  s.layout = vrc::host::MakeBrickLayout(s.vol.dims(), base);
  vrc::host::MapTable map(16);
  for (uint32_t v = 0; v < map.size(); ++v) map.set_entry(v, s.table[v & 0x7fff]);
  const vrc::host::MinMaxBlocks mm(s.vol, 1);
  const vrc::host::EmptySpace empty(mm, map);
  s.occ = vrc::host::OccupancyWords(vrc::host::ViewSkip(empty), kOb);
  return s;
}

// A view: BasisFromAngles (orthonormal, so that the image covers the box:
// ViewGeometry projects the box's corners on U, V and D), of `box`.
vrc::host::ViewGeometry MakeView(const Scene& s, double az, double el, vrc::host::BBox box) {
  return vrc::host::ViewGeometry(s.vol, vrc::host::BasisFromAngles(az, el), box);
}

struct Totals {
  uint64_t frames = 0, pixels = 0, samples = 0, skipped = 0, beats = 0, bursts = 0;
};

// The host's side of one part (0 or 1: with the back end).
class Host {
 public:
  Host(Bench& b, int part, Totals& t) : b_(b), p_(part), t_(t) {}

  void PowerUp() {
    const uint32_t id = 0x52430000u | kBits;
    Expect("part " + std::to_string(p_) + " ID", b_.ReadReg(p_, kId), id);
    // The register decode looks at address bits [19:18] and [6:2] only.
    Expect("ID at a byte address 3 past it", b_.Read(p_, kId * 4 + 3), id);
    Expect("ID with address bit 17 set", b_.Read(p_, 1u << 17 | kId * 4), id);
    // The write-only registers read 0, whatever was written.
    for (uint32_t r = kBasis; r <= kWaddr; ++r) {
      b_.WriteReg(p_, r, 0);
      Expect("register " + std::to_string(r), b_.ReadReg(p_, r), 0);
    }
    if (p_ == 2) return;
    for (int i = 0; i < 20 && !(b_.ReadReg(p_, kCtrl) & kInitDone); ++i) {
    }
    Check(b_.ReadReg(p_, kCtrl) & kInitDone, "SDRAM init never done");
    Check(b_.chip(p_).initialised(), "the chip is not initialised");
  }

  // Part 1's last test (the cache's error is sticky until reset): a burst
  // write to an address that is not a multiple of 8 sets the SDRAM error,
  // which CTRL b3 clears; then a beat whose cell lies past the volume sets
  // the cache's error (its pixel comes out all the same).
  void Errors(const Scene& s) {
    Expect("STATUS before the errors", b_.ReadReg(p_, kCtrl) & (kSdErr | kCacheErr), 0);
    b_.WriteReg(p_, kWaddr, 0xfff007);
    b_.WriteReg(p_, kCtrl, 16);
    Expect("STATUS SDRAM error after a burst at 0xfff007", b_.ReadReg(p_, kCtrl) & kSdErr, kSdErr);
    b_.WriteReg(p_, kCtrl, 8);
    Expect("STATUS SDRAM error after its clear", b_.ReadReg(p_, kCtrl) & kSdErr, 0);
    b_.WriteReg(p_, kBeatCell, s.vol.nx());
    b_.WriteReg(p_, kBeat, 1u << 24 | 1u << 25);
    int n = 0;
    while (!(b_.ReadReg(p_, kCtrl) & kPixReady)) Check(++n < 400, "no pixel after the bad cell");
    b_.ReadReg(p_, kPixBA);
    Expect("STATUS cache error after a cell past the volume", b_.ReadReg(p_, kCtrl) & kCacheErr,
           kCacheErr);
  }

  // The volume's non-zero bricks (burst writes), the table's used entries
  // and the occupancy words that differ from what the map holds.
  void Load(const Scene& s) {
    if (p_ != 2) {
      const std::vector<uint16_t> words = vrc::host::PackBricks(s.vol, s.layout);
      for (size_t w = 0; w < words.size(); w += 8) {
        if (std::all_of(words.begin() + w, words.begin() + w + 8, [](uint16_t v) { return !v; }))
          continue;
        for (int i = 0; i < 8; ++i) b_.Write(p_, kWbuf | i << 2, words[w + i]);
        b_.WriteReg(p_, kWaddr, static_cast<uint32_t>(s.layout.base + w));
        b_.WriteReg(p_, kCtrl, 16);
        ++t_.bursts;
      }
      Expect("STATUS after the volume's bursts", b_.ReadReg(p_, kCtrl) & (kWrPending | kSdErr), 0);
      for (uint32_t v = s.lo; v <= s.hi; ++v) b_.Write(p_, kTable | (v & 0x7fff) << 2, s.table[v & 0x7fff]);
    }
    for (size_t w = 0; w < s.occ.size(); ++w) {
      if (occ_.empty() || occ_[w] != s.occ[w])  // all of it the first time
        b_.Write(p_, kOcc | static_cast<uint32_t>(w) << 2, s.occ[w]);
    }
    occ_ = s.occ;
  }

  void Registers(const Scene& s, const vrc::host::ViewGeometry& g, bool nearest) {
    b_.WriteReg(p_, kRound, nearest);
    Expect("ROUND", b_.ReadReg(p_, kRound), nearest);
    const vrc::host::ViewBasis& bs = g.basis();
    const vrc::host::Q16Vec* vecs[3] = {&bs.u, &bs.v, &bs.d};
    if (p_ != 1) {
      for (int r = 0; r < 9; ++r)
        b_.WriteReg(p_, kBasis + r, static_cast<uint32_t>((*vecs[r / 3])[r % 3]) & 0x3ffff);
      const int64_t range[4] = {g.u_lo(), g.v_lo(), g.k_lo(), g.k_hi()};
      for (int r = 0; r < 4; ++r) b_.WriteReg(p_, kRange + r, static_cast<uint32_t>(range[r]) & 0xfffff);
      b_.WriteReg(p_, kW, g.width());
      b_.WriteReg(p_, kH, g.height());
      for (int a = 0; a < 3; ++a)
        b_.WriteReg(p_, kBox + a, (g.box().hi[a] - 1) << 16 | g.box().lo[a]);
    }
    for (int a = 0; a < 3; ++a) b_.WriteReg(p_, kDim + a, s.vol.dim(a) - 1);
    b_.WriteReg(p_, kBase, s.layout.base);
  }

  // One frame: registers, CTRL (flush and clear counters when `fresh`),
  // START, the pixels against the reference, then the counters.
  void Frame(const Scene& s, const vrc::host::ViewGeometry& g, bool nearest, bool fresh) {
    const uint64_t c0 = b_.cycles(), s0 = t_.samples, k0 = t_.skipped;
    lit_ = 0;
    Registers(s, g, nearest);
    if (fresh) {
      // Flush and clear the errors; the counters are cleared only at the
      // first frame, so that they count on over the rest.
      b_.WriteReg(p_, kCtrl, cache_ ? 2 | 8 : 2 | 4 | 8);
      if (cache_) counted_ = Counts();
      cache_ = std::make_unique<vrc::host::VoxelCacheModel>(s.layout, 3, 3, 3);
    }
    b_.WriteReg(p_, kCtrl, 1);
    if (p_ == 2) sig_ = 0;
    const vrc::host::Datapath dp{kBits, nearest ? vrc::host::Rounding::kNearest
                                                : vrc::host::Rounding::kTrunc};
    bool table_err = false;
    for (uint32_t j = 0; j < g.height(); ++j) {
      for (uint32_t i = 0; i < g.width(); ++i) {
        Accum want;
        for (int64_t k = g.k_lo(); k <= g.k_hi(); ++k) {
          const Q16Point pt = g.Point(i, j, k);
          const bool inside = g.Inside(pt);
          const bool end = k == g.k_hi();
          bool comp = false;
          if (inside) {
            const uint16_t v = vrc::host::TrilinearSample(s.vol, pt);
            const auto c = vrc::host::CellOf(pt);
            comp = !vrc::host::OccupancySkip(s.occ, kOb, c.x, c.y, c.z);
            dp.Sample(want, s.table[v & 0x7fff]);
            ++t_.samples;
            t_.skipped += !comp;
            table_err |= comp && v >= (1u << kTableBits);
          }
          if (comp || end) {
            if (cache_) cache_->Access(comp ? vrc::host::CellOf(pt) : vrc::host::CacheCell{}, nullptr);
            Fold(pt, comp, end);
            ++t_.beats;
          }
          if (p_ == 1 && (inside || end || k == g.k_lo())) Beat(pt, inside, end);
        }
        if (p_ != 2) Pixel(i, j, want);
      }
    }
    ++t_.frames;
    std::printf("rc_fpga: part %d frame %llu: %ux%u pixels (%s%llu with A > 0), %llu samples "
                "inside (%llu skipped), k %lld..%lld, %llu clocks\n", p_,
                static_cast<unsigned long long>(t_.frames), g.width(), g.height(),
                p_ == 2 ? "none read, " : "", static_cast<unsigned long long>(lit_),
                static_cast<unsigned long long>(t_.samples - s0),
                static_cast<unsigned long long>(t_.skipped - k0),
                static_cast<long long>(g.k_lo()), static_cast<long long>(g.k_hi()),
                static_cast<unsigned long long>(b_.cycles() - c0));
    std::fflush(stdout);
    for (int n = 0; n < 2000 && (b_.ReadReg(p_, kCtrl) & kBusy); ++n) {
    }
    const uint32_t st = b_.ReadReg(p_, kCtrl);
    Expect("STATUS at the frame's end (busy, pixel, cache, SDRAM, pending)",
           st & (kBusy | kPixReady | kCacheErr | kSdErr | kWrPending | kOpaque), 0);
    if (p_ == 2) {
      Expect("the front end's signature", b_.ReadReg(p_, kHits), sig_);
      return;
    }
    Expect("STATUS table error", (st & kTableErr) != 0, table_err);
    if (table_err) {
      b_.WriteReg(p_, kCtrl, 8);
      Expect("STATUS table error after its clear", b_.ReadReg(p_, kCtrl) & kTableErr, 0);
    }
    Expect("pixels out", b_.ReadReg(p_, kPixels), g.pixels());
    const std::array<uint64_t, 3> want = Counts();
    Expect("cache hits", b_.ReadReg(p_, kHits), want[0]);
    Expect("cache misses", b_.ReadReg(p_, kMisses), want[1]);
    Expect("cache bursts", b_.ReadReg(p_, kBursts), want[2]);
  }

 private:
  // The counters since the first frame's clear: the earlier volumes' models
  // (counted_) and this one's.
  std::array<uint64_t, 3> Counts() const {
    return {counted_[0] + cache_->hits(), counted_[1] + cache_->misses(),
            counted_[2] + cache_->bursts()};
  }
  // The front end's fold of a beat it forwards: {cell z y x 9 bits each,
  // frac z y x, composite, ray end} (vrc_rc_fpga_pipe.sv g_signature).
  void Fold(const Q16Point& pt, bool comp, bool end) {
    uint64_t cell = 0, frac = 0;
    for (int a = 0; a < 3; ++a) {
      cell |= static_cast<uint64_t>((pt[a] >> 16) & 0x1ff) << (9 * a);
      frac |= static_cast<uint64_t>((pt[a] >> 8) & 0xff) << (8 * a);
    }
    const uint64_t beat = cell << 26 | frac << 2 | uint64_t{comp} << 1 | end;
    sig_ = (sig_ << 1 | sig_ >> 31) ^ static_cast<uint32_t>(beat) ^ static_cast<uint32_t>(beat >> 32);
  }
  // Part 1: the beat written by the host (its cell only when it changes).
  void Beat(const Q16Point& pt, bool inside, bool end) {
    uint32_t cell = 0, frac = 0;
    for (int a = 0; a < 3; ++a) {
      cell |= static_cast<uint32_t>((pt[a] >> 16) & 0x1ff) << (9 * a);
      frac |= static_cast<uint32_t>((pt[a] >> 8) & 0xff) << (8 * a);
    }
    if (inside && cell != beat_cell_) {
      b_.WriteReg(p_, kBeatCell, cell);
      beat_cell_ = cell;
    }
    b_.WriteReg(p_, kBeat, frac | uint32_t{inside} << 24 | uint32_t{end} << 25);
  }
  void Pixel(uint32_t i, uint32_t j, const Accum& want) {
    int n = 0;
    while (!(b_.ReadReg(p_, kCtrl) & kPixReady)) Check(++n < 400, "no pixel");
    const uint32_t rg = b_.ReadReg(p_, kPixRG), ba = b_.ReadReg(p_, kPixBA);
    const Accum got{rg >> 16, rg & 0xffff, ba >> 16, ba & 0xffff};
    if (got != want) {
      char msg[160];
      std::snprintf(msg, sizeof msg,
                    "part %d pixel (%u, %u): R G B A %u %u %u %u, the reference %u %u %u %u", p_, i,
                    j, got.r, got.g, got.b, got.a, want.r, want.g, want.b, want.a);
      throw std::runtime_error(msg);
    }
    ++t_.pixels;
    lit_ += want.a != 0;
  }

  Bench& b_;
  int p_;
  Totals& t_;
  std::vector<uint16_t> occ_;
  std::unique_ptr<vrc::host::VoxelCacheModel> cache_;
  std::array<uint64_t, 3> counted_{};
  uint32_t sig_ = 0, beat_cell_ = ~0u;
  uint64_t lit_ = 0;  // pixels of this frame with A > 0
};

// A view of the basis U, V, D of `box`.
vrc::host::ViewGeometry BasisView(const Scene& s, vrc::host::Q16Vec u, vrc::host::Q16Vec v,
                                  vrc::host::Q16Vec d, vrc::host::BBox box) {
  vrc::host::ViewBasis b;
  b.u = u;
  b.v = v;
  b.d = d;
  return vrc::host::ViewGeometry(s.vol, b, box);
}

vrc::host::BBox Box(uint32_t x0, uint32_t y0, uint32_t z0, uint32_t x1, uint32_t y1, uint32_t z1) {
  vrc::host::BBox b;
  b.lo = {x0, y0, z0};
  b.hi = {x1, y1, z1};
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("VRC_SEED");
  const uint32_t seed = env ? static_cast<uint32_t>(std::strtoul(env, nullptr, 10))
                            : static_cast<uint32_t>(std::random_device{}());
  std::printf("rc_fpga: seed %u (replay with VRC_SEED=%u), B = %d\n", seed, seed, kBits);
  std::fflush(stdout);
  std::mt19937 rng(seed);
  const auto t0 = std::chrono::steady_clock::now();
  Bench bench;
  Totals tot;
  try {
    // Part 0, the whole pipeline: a volume of small values with empty space
    // around its blob, two views (the second on the warm cache), then one
    // of values across 2^15 high in the SDRAM (the table error).
    // The large volume is empty but for its blob near the far corner (the
    // occupancy map's reach, OB = 4, is 128 voxels an axis), so that only
    // the blob's bricks are written.
    const Scene a = MakeScene(rng, {128, 112, 100}, {100, 88, 70, 108, 96, 78}, 1, 200, 8);
    const Scene c = MakeScene(rng, {8, 6, 5}, {0, 0, 0, 8, 6, 5}, 32700, 32900, 0xffcba8);
    Host whole(bench, 0, tot);
    whole.PowerUp();
    whole.Load(a);
    whole.Frame(a, MakeView(a, 30, 20, Box(98, 86, 68, 109, 104, 79)), false, true);
    whole.Frame(a, MakeView(a, 215, -35, Box(99, 87, 69, 116, 96, 78)), true, false);
    whole.Load(c);
    whole.Frame(c, MakeView(c, 120, 60, vrc::host::BBox::Whole(c.vol)), true, true);
    // Part 1, the back end: the host's beats.
    const Scene d = MakeScene(rng, {7, 6, 5}, {1, 0, 1, 7, 5, 5}, 1, 150, 0x123450);
    Host back(bench, 1, tot);
    back.PowerUp();
    back.Load(d);
    back.Frame(d, MakeView(d, 300, -15, vrc::host::BBox::Whole(d.vol)), false, true);
    back.Errors(d);
    // Part 2, the front end: the signature of the beats of random views of
    // two boxes, and of the widest and the tallest images the volume makes
    // (U or V the diagonal (1, 1, 1), the other two vectors 1 / 65536 of a
    // voxel: a row or a column of 341 pixels, one sample each).
    std::uniform_real_distribution<double> az(0, 360), el(-89, 89);
    Host front(bench, 2, tot);
    front.PowerUp();
    front.Load(a);
    front.Frame(a, MakeView(a, az(rng), el(rng), Box(96, 80, 64, 128, 112, 100)), false,
                true);
    front.Frame(a, MakeView(a, az(rng), el(rng), Box(27, 29, 19, 60, 62, 54)), true,
                false);
    const vrc::host::Q16Vec diag = {65536, 65536, 65536}, tiny = {1, 0, 0}, tiny_z = {0, 0, -1};
    front.Frame(a, BasisView(a, diag, tiny, tiny_z, vrc::host::BBox::Whole(a.vol)), false, false);
    front.Frame(a, BasisView(a, tiny_z, diag, tiny, vrc::host::BBox::Whole(a.vol)), true, false);
    front.Frame(a, BasisView(a, diag, tiny, tiny_z, Box(0, 0, 0, 128, 112, 15)), false, false);
    front.Frame(a, BasisView(a, tiny_z, diag, tiny, Box(0, 0, 0, 128, 112, 15)), true, false);
    // Other sizes and boxes (the front end reads no voxel: no upload).
    const Scene e = MakeScene(rng, {77, 50, 57}, {20, 30, 40, 28, 38, 48}, 1, 60, 0);
    front.Load(e);
    front.Frame(e, MakeView(e, az(rng), el(rng), Box(5, 33, 41, 70, 45, 50)), false,
                false);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rc_fpga: FAILED after %llu clocks (seed %u): %s\n",
                 static_cast<unsigned long long>(bench.cycles()), seed, e.what());
    return 1;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("rc_fpga: agrees: %llu frames, %llu pixels bit for bit, %llu samples (%llu skipped), "
              "%llu beats, %llu bursts written; %llu clocks in %.1f s\n",
              static_cast<unsigned long long>(tot.frames), static_cast<unsigned long long>(tot.pixels),
              static_cast<unsigned long long>(tot.samples), static_cast<unsigned long long>(tot.skipped),
              static_cast<unsigned long long>(tot.beats), static_cast<unsigned long long>(tot.bursts),
              static_cast<unsigned long long>(bench.cycles()), s);
#if VM_COVERAGE
  if (argc > 1) bench.ctx().coveragep()->write(argv[1]);
#else
  (void)argc;
  (void)argv;
#endif
  return 0;
}
