// SPDX-License-Identifier: MIT
// The improved board's workload for `make coverage`: a Verilated
// vrc_imp_top (rtl/improved/) built with line and toggle coverage renders the
// rays of the cross-simulation vectors (gen_vectors.cc) the way the driver
// does (docs/BOARD.md): the table through WINDOW_A, then passes of START,
// the voxels packed two a word in back-to-back bursts into the FIFO (the odd
// tail to VOXEL1, CTRL between segments where the vectors change the
// rounding), and the image read back from WINDOW_B. A pass has one RAY_LEN,
// so each of its rays is cut to the shortest one's length L; every sample
// line carries the accumulators after it, so the expected pixel is the
// vectors' line for sample L - 1 of that ray. Passes of 1, 3, 8, 16 and 40
// rays (L = 1 keeps the pixel writer busy, long passes fill the FIFO), one
// ray of 2^17 - 1 transparent samples (the ray and sample counters' bits),
// STATUS polled during the bursts, every register, both windows' top words,
// and a reset with voxels in flight. Every read-back is checked.
// Then the shading stage and the MIP modes (issue 28): the reflectance map
// through its window, REFL_ZERO, the gradient-opacity table (every entry's
// bits both ways, writes above 128), passes of shaded samples under each
// SHADE setting and rounding against the contract's formulas (written out
// below), MIP, MinIP and the reserved mode 3 with plain and shaded samples,
// m read back beside the accumulators.
//
// Usage: coverage_imp_model VECTORS COVERAGE.dat POINTS.json
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "Vcov.h"
#include "coverage_bench.h"
#include "verilated.h"

namespace {

constexpr uint32_t kId = 0x00, kCtrl = 0x04, kStatus = 0x08, kStart = 0x0c;
constexpr uint32_t kRayLen = 0x10, kAccRG = 0x18, kAccBA = 0x1c,
                   kSamples = 0x20;
constexpr uint32_t kPixel = 0x24, kVoxel1 = 0x28, kFifo = 0x40000;
constexpr uint32_t kShade = 0x2c, kMode = 0x30, kGopac = 0x34, kReflZero = 0x38;
constexpr uint32_t kFifoShaded = 0x60000, kWindowRefl = 0xf8000;
constexpr uint32_t kWindowA = 0x80000, kWindowB = 0xc0000;
constexpr uint32_t kMaxRayLen = (1u << 17) - 1;

struct Sample {
  uint32_t voxel, round, a, r, g, b;
};
using Ray = std::vector<Sample>;

struct Cover {
  uint64_t trunc = 0, nearest = 0, passes = 0, tails = 0, ctrl_changes = 0;
  uint64_t fifo_full = 0, busy = 0, window_busy = 0, pixels = 0, long_ray = 0;
  uint64_t mip_pixels = 0;
};

class ImpHarness {
 public:
  explicit ImpHarness(Cover& cover) : cover_(cover) {}

  CoverageBench<Vcov>& bench() { return bench_; }
  Cover& cover() { return cover_; }

  void Expect(const char* what, uint32_t got, uint32_t want) {
    if (got != want) {
      char msg[160];
      std::snprintf(msg, sizeof msg, "%s: read 0x%08x, expected 0x%08x", what,
                    static_cast<unsigned>(got), static_cast<unsigned>(want));
      throw std::runtime_error(msg);
    }
  }

  void Poll() {
    const uint32_t s = bench_.Read(kStatus);
    cover_.busy += s & 1;
    cover_.fifo_full += (s >> 1) & 1;
    cover_.window_busy += (s >> 2) & 1;
  }

  void SetRound(uint32_t round) {
    if (round == round_) return;
    bench_.Write(kCtrl, round);
    ++cover_.ctrl_changes;
    round_ = round;
  }

  // Voxels into the FIFO, two a word, low half first; an odd one to VOXEL1.
  void Stream(const std::vector<uint32_t>& voxels) {
    size_t i = 0;
    for (; i + 1 < voxels.size(); i += 2) {
      bench_.Write(kFifo + 4 * ((i / 2) % 0x8000),
                   voxels[i] | voxels[i + 1] << 16);
      if ((i / 2) % 24 == 23) Poll();
    }
    if (i < voxels.size()) {
      bench_.Write(kVoxel1, voxels[i] | 0xabcd0000u);  // high half ignored
      ++cover_.tails;
    }
  }

  // One pass: each ray cut to `len` samples; pixels from `first` on.
  void Pass(const std::vector<Ray>& rays, uint32_t len, uint32_t first) {
    bench_.Write(kRayLen, len);
    Expect("RAY_LEN", bench_.Read(kRayLen), len);
    if (!rays.empty()) SetRound(rays[0][0].round);
    bench_.Write(kStart, first | 0xffff8000u);  // bits above 14 ignored
    std::vector<uint32_t> segment;
    uint64_t samples = 0;
    for (const Ray& ray : rays) {
      for (uint32_t k = 0; k < len; ++k) {
        const Sample& s = ray[k];
        if (s.round != round_) {
          Stream(segment);
          segment.clear();
          SetRound(s.round);
        }
        (s.round ? cover_.nearest : cover_.trunc)++;
        segment.push_back(s.voxel);
        ++samples;
      }
    }
    Stream(segment);
    Poll();
    Expect("SAMPLES", bench_.Read(kSamples), static_cast<uint32_t>(samples));
    Expect("PIXEL", bench_.Read(kPixel), (first + rays.size()) & 0x7fff);
    // The last capture cleared the datapath.
    Expect("ACC_RG after the pass", bench_.Read(kAccRG), 0);
    Expect("ACC_BA after the pass", bench_.Read(kAccBA), 0);
    for (size_t k = 0; k < rays.size(); ++k) {
      const Sample& s = rays[k][len - 1];
      const uint32_t pix = (first + k) & 0x7fff;
      Expect("pixel R, G", bench_.Read(kWindowB + 8 * pix), s.r << 16 | s.g);
      Expect("pixel B, A", bench_.Read(kWindowB + 8 * pix + 4),
             s.b << 16 | s.a);
      ++cover_.pixels;
    }
    ++cover_.passes;
  }

 private:
  CoverageBench<Vcov> bench_;
  Cover& cover_;
  uint32_t round_ = 0;
};

// The vectors' table and rays (single-core format; see gen_vectors.cc).
struct Vectors {
  std::vector<std::pair<uint32_t, uint32_t>> table, reads;
  std::vector<Ray> rays;
};

Vectors Parse(const char* path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string(path) + ": cannot open");
  Vectors v;
  uint32_t round = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    char op = 0;
    ls >> op;
    if (op == 'b') {
      int bits = 0;
      ls >> bits;
      if (bits != VRC_COV_BITS)
        throw std::runtime_error("vectors for another B");
    } else if (op == 't' || op == 'v') {
      uint32_t index = 0, entry = 0;
      ls >> std::hex >> index >> entry;
      (op == 't' ? v.table : v.reads).push_back({index, entry});
    } else if (op == 'm') {
      ls >> round;
    } else if (op == 'c') {
      if (v.rays.empty() || !v.rays.back().empty()) v.rays.emplace_back();
    } else if (op == 's' || op == 'q') {
      unsigned long long idx = 0;
      uint32_t entry = 0, f = 0;
      Sample s{};
      s.round = round;
      ls >> std::dec >> idx >> std::hex >> s.voxel >> entry >> std::dec >>
          s.a >> s.r >> s.g >> s.b >> f;
      if (!ls) throw std::runtime_error("bad sample line: " + line);
      if (v.rays.empty()) v.rays.emplace_back();
      v.rays.back().push_back(s);
    } else if (op == 'e') {
      break;
    }
  }
  if (!v.rays.empty() && v.rays.back().empty()) v.rays.pop_back();
  return v;
}

// The contract (docs/DATAPATH.md "One sample", "The shaded sample").
struct Acc {
  uint32_t a = 0, r = 0, g = 0, b = 0;
};
void RefSample(Acc& c, uint32_t e, uint32_t round) {
  const uint32_t one = 1u << (VRC_COV_BITS - 1), max = (1u << VRC_COV_BITS) - 1;
  const uint32_t h = round ? 64 : 0, w = ((one - c.a) * (e >> 24) + h) / 128;
  auto add = [&](uint32_t acc, uint32_t x) { return std::min(acc + (w * x + h) / 128, max); };
  c.a += w;
  c.r = add(c.r, (e >> 16) & 0xff);
  c.g = add(c.g, (e >> 8) & 0xff);
  c.b = add(c.b, e & 0xff);
}
uint32_t RefShade(uint32_t e, uint32_t refl, uint32_t fg, uint32_t round) {
  const uint32_t h = round ? 64 : 0, fd = refl >> 8, fs = refl & 0xff;
  auto x = [&](uint32_t c) { return std::min<uint32_t>((c * fd + 255 * fs + h) / 128, 255); };
  return ((e >> 24) * fg + h) / 128 << 24 | x((e >> 16) & 0xff) << 16 |
         x((e >> 8) & 0xff) << 8 | x(e & 0xff);
}

struct ShadedSample {
  uint32_t value, dir, mag;
};

class ShadeWorkload {
 public:
  ShadeWorkload(ImpHarness& h, uint32_t seed) : h_(h), b_(h.bench()), lcg_(seed) {}

  uint32_t Next() {
    lcg_ = lcg_ * 1103515245u + 12345u;
    return lcg_ >> 8;
  }

  void Run() {
    // Table entries at values spread over all 16 bits.
    for (uint32_t k = 0; k < 48; ++k) {
      const uint32_t v = k == 0 ? 0xffffu : k == 1 ? 0 : (Next() & 0xffff);
      const uint32_t e = (Next() % 129) << 24 | (Next() & 0xffffff);
      b_.Write(kWindowA + 4 * v, e);
      table_[v] = e;
    }
    values_.clear();
    for (const auto& kv : table_) values_.push_back(kv.first);
    // The reflectance map, every word; entry 16384 by REFL_ZERO.
    refl_.assign(16385, 0);
    for (uint32_t k = 0; k < 8192; ++k) {
      const uint32_t w = k == 0 ? 0xffffffffu : k == 1 ? 0 : Next() ^ Next() << 8;
      b_.Write(kWindowRefl + 4 * k, w);
      refl_[2 * k] = w >> 16;
      refl_[2 * k + 1] = w & 0xffff;
    }
    h_.Expect("window REFL word", b_.Read(kWindowRefl + 4 * 8191),
              refl_[16382] << 16 | refl_[16383]);
    for (uint32_t z : {0xffffu, 0u, 0x8000u}) {
      b_.Write(kReflZero, z | 0xabcd0000u);
      h_.Expect("REFL_ZERO", b_.Read(kReflZero), z);
    }
    refl_[16384] = 0x8000;
    // The gradient-opacity table: every entry's bits up and down, a byte
    // above 128 stored as 128, then its working values.
    for (uint32_t fill : {0x7fu, 0xffu, 0x00u}) {
      for (uint32_t m = 0; m < 256; ++m) b_.Write(kGopac, m << 8 | fill);
    }
    fg_.assign(256, 0);
    for (uint32_t m = 0; m < 256; ++m) {
      const uint32_t f = m % 7 == 0 ? 200 + m % 50 : Next() % 129;
      b_.Write(kGopac, 0xffff0000u | m << 8 | f);
      fg_[m] = std::min<uint32_t>(f, 128);
    }
    for (uint32_t sh = 0; sh < 4; ++sh) {
      b_.Write(kShade, sh | 0xfffffffcu);
      h_.Expect("SHADE", b_.Read(kShade), sh);
      for (uint32_t round = 0; round < 2; ++round) {
        for (uint32_t len : {1u, 2u, 3u, 5u, 9u}) Composite(sh, round, len, 6 + Next() % 10);
      }
    }
    Composite(3, 1, 4, 200);  // long enough to fill the FIFO
    for (uint32_t mode : {1u, 2u, 3u}) {
      b_.Write(kMode, mode | 0xfffffffcu);
      h_.Expect("MODE", b_.Read(kMode), mode);
      for (uint32_t round = 0; round < 2; ++round) {
        for (uint32_t len : {1u, 3u, 6u}) {
          Mip(mode, round, len, 5 + Next() % 12, true);
          Mip(mode, round, len, 5 + Next() % 12, false);
        }
      }
    }
    b_.Write(kMode, 0);
    b_.Write(kShade, 0);
  }

 private:
  ShadedSample Sample() {
    const uint32_t r = Next();
    return {values_[r % values_.size()],
            r % 11 == 0 ? 16384u : r % 13 == 0 ? 16383u : Next() % 16384, Next() & 0xff};
  }

  void Send(const std::vector<ShadedSample>& s, bool shaded) {
    if (shaded) {
      for (size_t i = 0; i < s.size(); ++i) {
        const uint32_t at = kFifoShaded + 8 * (i % 0x4000);
        b_.Write(at, (s[i].dir & 0x7fff) << 16 | s[i].value | 0x80000000u);
        b_.Write(at + 4, s[i].mag | 0xffffff00u);
        if (i % 40 == 39) h_.Poll();
      }
    } else {
      std::vector<uint32_t> v;
      for (const auto& x : s) v.push_back(x.value);
      h_.Stream(v);
    }
  }

  void Start(uint32_t round, uint32_t len, uint32_t first) {
    h_.SetRound(round);
    b_.Write(kRayLen, len);
    b_.Write(kStart, first);
  }

  void Composite(uint32_t sh, uint32_t round, uint32_t len, uint32_t rays) {
    const uint32_t first = Next() % (28672 - rays);
    Start(round, len, first);
    std::vector<ShadedSample> s(len * rays);
    for (auto& x : s) x = Sample();
    Send(s, true);
    h_.Poll();
    for (uint32_t r = 0; r < rays; ++r) {
      Acc want;
      for (uint32_t i = 0; i < len; ++i) {
        const ShadedSample& x = s[r * len + i];
        const uint32_t refl = (sh & 1) ? refl_[x.dir] : 0x8000u;
        const uint32_t fg = (sh & 2) ? fg_[x.mag] : 128u;
        RefSample(want, RefShade(table_.at(x.value), refl, fg, round), round);
      }
      const uint32_t pix = first + r;
      h_.Expect("shaded pixel R, G", b_.Read(kWindowB + 8 * pix), want.r << 16 | want.g);
      h_.Expect("shaded pixel B, A", b_.Read(kWindowB + 8 * pix + 4), want.b << 16 | want.a);
      h_.cover().pixels++;
    }
    h_.cover().passes++;
  }

  void Mip(uint32_t mode, uint32_t round, uint32_t len, uint32_t rays, bool shaded) {
    const uint32_t first = Next() % (16384 - rays);
    Start(round, len, first);
    std::vector<ShadedSample> s(len * rays);
    for (auto& x : s) x = Sample();
    Send(s, shaded);
    h_.Poll();
    for (uint32_t r = 0; r < rays; ++r) {
      uint32_t m = s[r * len].value;
      for (uint32_t i = 1; i < len; ++i) {
        const uint32_t v = s[r * len + i].value;
        m = mode == 1 ? std::max(m, v) : std::min(m, v);
      }
      Acc want;
      RefSample(want, table_.at(m), round);
      const uint32_t pix = first + r;
      h_.Expect("MIP pixel R, G", b_.Read(kWindowB + 16 * pix), want.r << 16 | want.g);
      h_.Expect("MIP pixel B, A", b_.Read(kWindowB + 16 * pix + 4), want.b << 16 | want.a);
      h_.Expect("MIP pixel m", b_.Read(kWindowB + 16 * pix + 8), m << 16);
      h_.cover().pixels++;
    }
    h_.cover().passes++;
    h_.cover().mip_pixels += rays;
  }

  ImpHarness& h_;
  CoverageBench<Vcov>& b_;
  uint32_t lcg_;
  std::map<uint32_t, uint32_t> table_;
  std::vector<uint32_t> values_, refl_, fg_;
};

// Registers, windows, a long transparent ray and a reset mid-stream.
void Corners(ImpHarness& h, const Vectors& v, uint32_t transparent) {
  CoverageBench<Vcov>& b = h.bench();
  h.Expect("ID", b.Read(kId), 0x56520200u | VRC_COV_BITS);
  b.Write(kId, 0xffffffffu);  // read-only
  h.Expect("ID after a write", b.Read(kId), 0x56520200u | VRC_COV_BITS);
  for (uint32_t reg = 0; reg < 0x100; reg += 4) b.Read(reg);
  for (uint32_t low = 1; low < 4; ++low) b.Read(kStatus + low);
  h.Expect("outside the map", b.Read(0x00100), 0);
  h.Expect("outside the map", b.Read(0x20000), 0);
  b.Write(0x00100, 0);
  b.Write(0x3c, 0);  // no register
  // The windows' extreme words, each address and data bit both ways.
  for (uint32_t win : {kWindowA, kWindowB}) {
    for (uint32_t word : {0xffffu, 0x5555u, 0xaaaau, 0x8000u}) {
      if (win == kWindowA &&
          std::any_of(v.table.begin(), v.table.end(),
                      [&](auto& e) { return e.first == word; })) {
        continue;
      }
      b.Write(win + 4 * word, 0x5a5a5a5au ^ word);
      h.Poll();  // the window is still busy with the write
      h.Expect("window word", b.Read(win + 4 * word), 0x5a5a5a5au ^ word);
      b.Write(win + 4 * word, ~(0x5a5a5a5au ^ word));
      h.Expect("window word", b.Read(win + 4 * word), ~(0x5a5a5a5au ^ word));
      if (win == kWindowA) b.Write(win + 4 * word, 0);
    }
  }
  // One ray of 2^17 - 1 samples of a transparent entry: it stays zero.
  Ray ray(kMaxRayLen, Sample{transparent, 0, 0, 0, 0, 0});
  h.Pass({ray}, kMaxRayLen, 0x7fff);
  h.cover().long_ray = 1;
  // A reset with voxels in the FIFO and a sample in the datapath.
  b.Write(kRayLen, 5);
  b.Write(kStart, 0);
  for (int i = 0; i < 8; ++i) b.Write(kFifo + 4 * i, transparent * 0x10001u);
  b.Reset();
  h.Expect("RAY_LEN after reset", b.Read(kRayLen), 1);
  h.Expect("CTRL after reset", b.Read(kCtrl), 0);
  h.Expect("SAMPLES after reset", b.Read(kSamples), 0);
}

int Run(const char* vectors, const char* dat, const char* json) {
  const Vectors v = Parse(vectors);
  Cover cover;
  ImpHarness h(cover);
  CoverageBench<Vcov>& b = h.bench();
  std::set<uint32_t> used;
  for (const auto& [index, entry] : v.table) {
    b.Write(kWindowA + 4 * index, entry);
    used.insert(index);
  }
  for (const auto& [index, entry] : v.reads)
    h.Expect("table read-back", b.Read(kWindowA + 4 * index), entry);
  uint32_t transparent = 1;
  while (used.count(transparent)) ++transparent;
  b.Write(kWindowA + 4 * transparent, 0x00ffffffu);  // a = 0: a weight of zero
  // Passes of 1, 3, 8, 16, 40 rays in turn, from pixels spread over bank B.
  const size_t sizes[] = {1, 3, 8, 16, 40};
  uint32_t first = 0, lcg = 12345;
  for (size_t r = 0, n = 0; r < v.rays.size(); ++n) {
    const size_t count = std::min(sizes[n % 5], v.rays.size() - r);
    std::vector<Ray> rays(v.rays.begin() + r, v.rays.begin() + r + count);
    uint32_t len = kMaxRayLen;
    for (const Ray& ray : rays) len = std::min<uint32_t>(len, ray.size());
    h.Pass(rays, len, first);
    r += count;
    lcg = lcg * 1103515245u + 12345u;
    first = (lcg >> 8) % (0x8000 - 40);
  }
  ShadeWorkload(h, lcg).Run();
  b.Write(kWindowA + 4 * transparent, 0x00ffffffu);  // it may have drawn this value
  Corners(h, v, transparent);
  b.Idle();
  b.ctx().coveragep()->write(dat);

  std::FILE* out = std::fopen(json, "w");
  if (!out) throw std::runtime_error(std::string(json) + ": cannot write");
  std::fprintf(
      out,
      "{\"harness\": \"improved\", \"bits\": %d, \"cover\": "
      "{\"rounding_trunc\": %llu, "
      "\"rounding_nearest\": %llu, \"passes\": %llu, \"odd_tails\": %llu, "
      "\"ctrl_between_segments\": %llu, \"status_fifo_full\": %llu, "
      "\"status_busy\": %llu, \"status_window_busy\": %llu, \"long_ray\": "
      "%llu, \"mip_pixels\": %llu}, "
      "\"pixels_checked\": %llu, \"cycles\": %llu}\n",
      VRC_COV_BITS, (unsigned long long)cover.trunc,
      (unsigned long long)cover.nearest, (unsigned long long)cover.passes,
      (unsigned long long)cover.tails, (unsigned long long)cover.ctrl_changes,
      (unsigned long long)cover.fifo_full, (unsigned long long)cover.busy,
      (unsigned long long)cover.window_busy, (unsigned long long)cover.long_ray,
      (unsigned long long)cover.mip_pixels,
      (unsigned long long)cover.pixels, (unsigned long long)b.cycles());
  std::fclose(out);
  std::printf(
      "coverage (improved board) B=%d: %llu passes, %llu pixels checked, FIFO "
      "full on "
      "%llu polls\n",
      VRC_COV_BITS, (unsigned long long)cover.passes,
      (unsigned long long)cover.pixels, (unsigned long long)cover.fifo_full);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(
        stderr, "usage: coverage_imp_model VECTORS COVERAGE.dat POINTS.json\n");
    return 2;
  }
  try {
    return Run(argv[1], argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coverage (improved board): %s\n", e.what());
    return 1;
  }
}
