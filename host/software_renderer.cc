// The software engines: the bit-exact fixed-point one and "maximum".
//
// The fixed-point engine walks rays eight at a time: eight neighbours along
// u, aligned to 8, advance one sample together, one 32-bit vector lane a ray
// (AVX2 where the machine has it, a scalar loop elsewhere). Along y and z
// the eight voxels of a step are neighbours in memory (u runs along x); along
// x each ray is contiguous, so eight rays' next eight samples are loaded and
// transposed in registers. Either way the inner loop reads memory in order,
// so every direction costs the same (the paper's x direction was slowest
// because of the cache). An aligned group of eight lies in one block of
// host/empty_space.h, so empty-space skipping is decided once a group and
// block, and the early stop at A = ONE once every eight samples.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define VRC_HAVE_X86 1
#else
#define VRC_HAVE_X86 0
#endif

#include "host/empty_space.h"
#include "host/renderer.h"

namespace vrc::host {

namespace {

constexpr uint32_t kLanes = 8;  // rays a group; divides kBlockEdge
static_assert(kBlockEdge % kLanes == 0, "a group must lie in one block");

int ThreadCount(int requested, uint64_t rows) {
  int n = requested > 0 ? requested
                        : static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(n, 1);
  return static_cast<int>(
      std::max<uint64_t>(1, std::min<uint64_t>(static_cast<uint64_t>(n), rows)));
}

// Runs body(v) for v in [v0, v1) over `threads` threads, one row at a time
// from a shared counter so that the work stays balanced.
template <typename Body>
void ParallelRows(uint32_t v0, uint32_t v1, int threads, const RenderParams& p,
                  Body body) {
  std::atomic<uint32_t> next{v0};
  std::atomic<uint32_t> done{0};
  const uint32_t rows = v1 - v0;
  // A throwing progress callback (a cancelled job) or body stops every
  // worker; the first exception is rethrown once all have joined.
  std::mutex mu;
  std::exception_ptr failure;
  auto worker = [&](bool report) {
    try {
      for (;;) {
        const uint32_t v = next.fetch_add(1);
        if (v >= v1) break;
        body(v);
        const uint32_t d = done.fetch_add(1) + 1;
        if (report && p.progress && (d % 16 == 0 || d == rows)) {
          p.progress(static_cast<double>(d) / rows);
        }
      }
    } catch (...) {
      next = v1;
      std::lock_guard<std::mutex> lock(mu);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, false);
  worker(true);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (p.progress) p.progress(1.0);
}

// The blocks a render skips with: the caller's, or built for this render.
struct Skipping {
  std::shared_ptr<const MinMaxBlocks> blocks;
  std::unique_ptr<EmptySpace> empty;
};

Skipping MakeSkipping(const Volume& vol, const MapTable& map,
                      const RenderParams& p) {
  Skipping s;
  if (!p.skip) return s;
  if (p.blocks && p.blocks->Fits(vol)) {
    s.blocks = p.blocks;
  } else {
    s.blocks = std::make_shared<MinMaxBlocks>(vol, p.threads);
  }
  s.empty = std::make_unique<EmptySpace>(*s.blocks, map);
  return s;
}

// What every group of a fixed-point render shares.
struct Job {
  const RayGeometry* g = nullptr;
  const uint32_t* lut = nullptr;
  const uint16_t* vox = nullptr;
  Datapath dp;
  uint32_t stop = 0;  // a ray stops once A >= stop (ONE + 1: never)
  const EmptySpace* empty = nullptr;
  AccumImage* out = nullptr;
};

// The lanes of group `ug` (its first u, a multiple of kLanes) inside the
// box, as a bit mask.
uint32_t ValidLanes(const RayGeometry& g, uint32_t ug) {
  uint32_t m = 0;
  for (uint32_t l = 0; l < kLanes; ++l) {
    if (ug + l >= g.u0 && ug + l < g.u1) m |= 1u << l;
  }
  return m;
}

// The runs of a group: those of the empty-space structure, or the whole ray.
void GroupRuns(const Job& j, uint32_t ug, uint32_t v,
               std::vector<SampleRun>* runs) {
  if (j.empty) {
    j.empty->RayRuns(*j.g, ug, v, runs);
  } else {
    runs->assign(1, SampleRun{0, j.g->samples_per_ray()});
  }
}

// The plain engine: one ray at a time, for machines without AVX2 (and the
// cross-check of the vector one, VRC_SOFTWARE_SCALAR=1).
uint64_t ScalarRow(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
  const RayGeometry& g = *j.g;
  const int64_t step = g.Step();
  uint64_t count = 0;
  for (uint32_t ug = g.u0 / kLanes * kLanes; ug < g.u1; ug += kLanes) {
    GroupRuns(j, ug, v, &runs);
    for (uint32_t u = std::max(ug, g.u0); u < std::min(ug + kLanes, g.u1); ++u) {
      const uint16_t* ray = j.vox + g.FirstSample(u, v);
      Accum a;
      for (const SampleRun& r : runs) {
        const uint16_t* s = ray + step * static_cast<int64_t>(r.begin);
        uint32_t i = r.begin;
        for (; i < r.end && a.a < j.stop; ++i, s += step) {
          j.dp.Sample(a, j.lut[*s]);
        }
        count += i - r.begin;
        if (a.a >= j.stop) break;
      }
      j.out->set(u, v, a);
    }
  }
  return count;
}

#if VRC_HAVE_X86

#define VRC_AVX2 __attribute__((target("avx2")))
#define VRC_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

struct Consts {
  __m256i one, max, h, stop, m8;
};

struct Lanes {
  __m256i a, r, g, b, n;  // the four accumulators and samples composited
};

// One sample of eight rays, per the contract, lane by lane. With kStop a ray
// at or past `stop` is left alone (its weight masked to 0, which changes no
// accumulator in either rounding) and not counted.
template <bool kStop>
VRC_AVX2_INLINE void Sample8(Lanes& s, __m128i vox, const uint32_t* lut,
                             const Consts& c) {
  const __m256i e = _mm256_i32gather_epi32(reinterpret_cast<const int*>(lut),
                                           _mm256_cvtepu16_epi32(vox), 4);
  const __m256i t = _mm256_sub_epi32(c.one, s.a);
  __m256i w = _mm256_srli_epi32(
      _mm256_add_epi32(_mm256_mullo_epi32(t, _mm256_srli_epi32(e, 24)), c.h), 7);
  if (kStop) {
    const __m256i active = _mm256_cmpgt_epi32(c.stop, s.a);
    w = _mm256_and_si256(w, active);
    s.n = _mm256_sub_epi32(s.n, active);
  }
  s.a = _mm256_add_epi32(s.a, w);
  const __m256i cr = _mm256_and_si256(_mm256_srli_epi32(e, 16), c.m8);
  const __m256i cg = _mm256_and_si256(_mm256_srli_epi32(e, 8), c.m8);
  const __m256i cb = _mm256_and_si256(e, c.m8);
  s.r = _mm256_min_epu32(
      _mm256_add_epi32(s.r, _mm256_srli_epi32(
                                _mm256_add_epi32(_mm256_mullo_epi32(w, cr), c.h), 7)),
      c.max);
  s.g = _mm256_min_epu32(
      _mm256_add_epi32(s.g, _mm256_srli_epi32(
                                _mm256_add_epi32(_mm256_mullo_epi32(w, cg), c.h), 7)),
      c.max);
  s.b = _mm256_min_epu32(
      _mm256_add_epi32(s.b, _mm256_srli_epi32(
                                _mm256_add_epi32(_mm256_mullo_epi32(w, cb), c.h), 7)),
      c.max);
}

// Whether any ray of `valid` has yet to reach `stop`.
VRC_AVX2_INLINE bool AnyActive(const Lanes& s, const Consts& c, uint32_t valid) {
  const __m256i active = _mm256_cmpgt_epi32(c.stop, s.a);
  return (static_cast<uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(active))) &
          valid) != 0;
}

// 8 x 8 16-bit transpose: in[l] holds eight samples of ray l; out[m] holds
// sample m of the eight rays.
VRC_AVX2_INLINE void Transpose8(const __m128i in[8], __m128i out[8]) {
  const __m128i t0 = _mm_unpacklo_epi16(in[0], in[1]);
  const __m128i t1 = _mm_unpackhi_epi16(in[0], in[1]);
  const __m128i t2 = _mm_unpacklo_epi16(in[2], in[3]);
  const __m128i t3 = _mm_unpackhi_epi16(in[2], in[3]);
  const __m128i t4 = _mm_unpacklo_epi16(in[4], in[5]);
  const __m128i t5 = _mm_unpackhi_epi16(in[4], in[5]);
  const __m128i t6 = _mm_unpacklo_epi16(in[6], in[7]);
  const __m128i t7 = _mm_unpackhi_epi16(in[6], in[7]);
  const __m128i s0 = _mm_unpacklo_epi32(t0, t2);
  const __m128i s1 = _mm_unpackhi_epi32(t0, t2);
  const __m128i s2 = _mm_unpacklo_epi32(t1, t3);
  const __m128i s3 = _mm_unpackhi_epi32(t1, t3);
  const __m128i s4 = _mm_unpacklo_epi32(t4, t6);
  const __m128i s5 = _mm_unpackhi_epi32(t4, t6);
  const __m128i s6 = _mm_unpacklo_epi32(t5, t7);
  const __m128i s7 = _mm_unpackhi_epi32(t5, t7);
  out[0] = _mm_unpacklo_epi64(s0, s4);
  out[1] = _mm_unpackhi_epi64(s0, s4);
  out[2] = _mm_unpacklo_epi64(s1, s5);
  out[3] = _mm_unpackhi_epi64(s1, s5);
  out[4] = _mm_unpacklo_epi64(s2, s6);
  out[5] = _mm_unpackhi_epi64(s2, s6);
  out[6] = _mm_unpacklo_epi64(s3, s7);
  out[7] = _mm_unpackhi_epi64(s3, s7);
}

// Rays along y or z: u runs along x, so lane l's sample i is at
// base + l + i * step. `lanes` < 8 when the group hangs over the volume's
// edge (those voxels are copied, the rest read as value 0).
template <bool kStop>
VRC_AVX2 void GroupAlongRows(const Job& j, const Consts& c,
                             const std::vector<SampleRun>& runs,
                             const uint16_t* base, int64_t step, uint32_t lanes,
                             uint32_t valid, Lanes& s) {
  for (const SampleRun& r : runs) {
    const uint16_t* p = base + step * static_cast<int64_t>(r.begin);
    uint32_t i = r.begin;
    if (lanes == kLanes) {
      while (i < r.end) {
        const uint32_t e = std::min(r.end, i + 8);
        for (; i < e; ++i, p += step) {
          Sample8<kStop>(s, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                         j.lut, c);
        }
        if (kStop && !AnyActive(s, c, valid)) return;
      }
    } else {
      alignas(16) uint16_t tmp[kLanes] = {};
      for (; i < r.end; ++i, p += step) {
        std::memcpy(tmp, p, lanes * sizeof(uint16_t));
        Sample8<kStop>(s, _mm_load_si128(reinterpret_cast<const __m128i*>(tmp)),
                       j.lut, c);
        if (kStop && (i & 7) == 7 && !AnyActive(s, c, valid)) return;
      }
    }
  }
}

// Rays along x: each ray is contiguous (step +-1), lane l starts at ray[l].
// Eight samples of the eight rays are loaded and transposed at a time.
template <bool kStop>
VRC_AVX2 void GroupAlongX(const Job& j, const Consts& c,
                          const std::vector<SampleRun>& runs,
                          const uint16_t* const ray[kLanes], bool negative,
                          uint32_t valid, Lanes& s) {
  for (const SampleRun& r : runs) {
    uint32_t i = r.begin;
    for (; i + 8 <= r.end; i += 8) {
      __m128i in[kLanes], out[kLanes];
      for (uint32_t l = 0; l < kLanes; ++l) {
        const uint16_t* p = negative ? ray[l] - i - 7 : ray[l] + i;
        in[l] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      }
      Transpose8(in, out);
      if (negative) {
        for (int m = 7; m >= 0; --m) Sample8<kStop>(s, out[m], j.lut, c);
      } else {
        for (int m = 0; m < 8; ++m) Sample8<kStop>(s, out[m], j.lut, c);
      }
      if (kStop && !AnyActive(s, c, valid)) return;
    }
    for (; i < r.end; ++i) {
      alignas(16) uint16_t tmp[kLanes];
      for (uint32_t l = 0; l < kLanes; ++l) tmp[l] = negative ? *(ray[l] - i) : ray[l][i];
      Sample8<kStop>(s, _mm_load_si128(reinterpret_cast<const __m128i*>(tmp)), j.lut,
                     c);
    }
    if (kStop && !AnyActive(s, c, valid)) return;
  }
}

template <bool kStop>
VRC_AVX2 uint64_t VectorRow(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
  const RayGeometry& g = *j.g;
  Consts c;
  c.one = _mm256_set1_epi32(static_cast<int>(j.dp.One()));
  c.max = _mm256_set1_epi32(static_cast<int>(j.dp.Max()));
  c.h = _mm256_set1_epi32(static_cast<int>(j.dp.Half()));
  c.stop = _mm256_set1_epi32(static_cast<int>(j.stop));
  c.m8 = _mm256_set1_epi32(0xff);
  const bool along_x = g.dir.axis == 0;
  uint64_t count = 0;
  for (uint32_t ug = g.u0 / kLanes * kLanes; ug < g.u1; ug += kLanes) {
    GroupRuns(j, ug, v, &runs);
    const uint32_t valid = ValidLanes(g, ug);
    Lanes s;
    s.a = s.r = s.g = s.b = s.n = _mm256_setzero_si256();
    if (along_x) {
      const uint16_t* ray[kLanes];
      for (uint32_t l = 0; l < kLanes; ++l) {
        // Lanes outside the box read the box's first ray and are dropped.
        const uint32_t u = (valid >> l & 1) ? ug + l : g.u0;
        ray[l] = j.vox + g.FirstSample(u, v);
      }
      GroupAlongX<kStop>(j, c, runs, ray, g.dir.negative, valid, s);
    } else {
      const uint32_t lanes = std::min(kLanes, g.width - ug);
      GroupAlongRows<kStop>(j, c, runs, j.vox + g.FirstSample(ug, v), g.Step(),
                            lanes, valid, s);
    }
    alignas(32) uint32_t a[kLanes], r[kLanes], gr[kLanes], b[kLanes], n[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a), s.a);
    _mm256_store_si256(reinterpret_cast<__m256i*>(r), s.r);
    _mm256_store_si256(reinterpret_cast<__m256i*>(gr), s.g);
    _mm256_store_si256(reinterpret_cast<__m256i*>(b), s.b);
    _mm256_store_si256(reinterpret_cast<__m256i*>(n), s.n);
    const uint64_t run_samples = kStop ? 0 : EmptySpace::RunSamples(runs);
    for (uint32_t l = 0; l < kLanes; ++l) {
      if (!(valid >> l & 1)) continue;
      j.out->set(ug + l, v, Accum{r[l], gr[l], b[l], a[l]});
      count += kStop ? n[l] : run_samples;
    }
  }
  return count;
}

bool HaveAvx2() {
  static const bool have = [] {
    const char* force = std::getenv("VRC_SOFTWARE_SCALAR");
    if (force && *force && std::strcmp(force, "0") != 0) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return have;
}

#else

bool HaveAvx2() { return false; }

#endif  // VRC_HAVE_X86

uint64_t Row(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
#if VRC_HAVE_X86
  if (HaveAvx2()) {
    return j.stop <= j.dp.One() ? VectorRow<true>(j, v, runs)
                                : VectorRow<false>(j, v, runs);
  }
#endif
  return ScalarRow(j, v, runs);
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

class SoftwareRenderer : public Renderer {
 public:
  std::string name() const override { return "software"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.accum = AccumImage(g.width, g.height, p.datapath.bits);
    Job j;
    j.g = &g;
    j.lut = map.entries().data();
    j.vox = vol.data();
    j.dp = p.datapath;
    j.out = &res.accum;
    const uint32_t one = j.dp.One();
    // The exact stop (A = ONE) is skipping; a lossy threshold lowers it.
    j.stop = p.skip ? one : one + 1;
    if (p.ert_threshold > 0) {
      j.stop = std::min<uint32_t>(
          j.stop, static_cast<uint32_t>(p.ert_threshold * one + 0.999999));
      res.stats.lossy = p.ert_threshold < 1;
    }
    const Skipping skipping = MakeSkipping(vol, map, p);
    j.empty = skipping.empty.get();
    std::atomic<uint64_t> visited{0};
    if (!(j.empty && j.empty->AllEmpty())) {
      ParallelRows(g.v0, g.v1, ThreadCount(p.threads, g.v1 - g.v0), p,
                   [&](uint32_t v) {
                     thread_local std::vector<SampleRun> runs;
                     visited += Row(j, v, runs);
                   });
    }
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = visited;
    res.stats.seconds = Seconds(start);
    return res;
  }
};

class MaximumRenderer : public Renderer {
 public:
  std::string name() const override { return "maximum"; }
  bool fixed_point() const override { return false; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.fixed_point = false;
    res.real = FloatImage(g.width, g.height);
    // The table in double, once.
    std::vector<double> table(uint64_t{map.size()} * 4);
    for (uint32_t i = 0; i < map.size(); ++i) {
      const uint32_t e = map.entry(i);
      table[4 * i + 0] = EntryR(e) / 255.0;
      table[4 * i + 1] = EntryG(e) / 255.0;
      table[4 * i + 2] = EntryB(e) / 255.0;
      table[4 * i + 3] = EntryA(e) / 128.0;
    }
    const uint16_t* vox = vol.data();
    const int64_t step = g.Step();
    // Once A = 1 exactly, w = 0 and nothing changes: stopping there is exact.
    double stop = p.skip ? 1.0 : 2.0;
    if (p.ert_threshold > 0) stop = std::min(stop, p.ert_threshold);
    res.stats.lossy = p.ert_threshold > 0 && p.ert_threshold < 1;
    const Skipping skipping = MakeSkipping(vol, map, p);
    const EmptySpace* empty = skipping.empty.get();
    const uint32_t n = g.samples_per_ray();
    std::atomic<uint64_t> visited{0};
    ParallelRows(
        g.v0, g.v1, ThreadCount(p.threads, g.v1 - g.v0), p, [&](uint32_t v) {
          thread_local std::vector<SampleRun> runs;
          uint64_t count = 0;
          for (uint32_t u = g.u0; u < g.u1; ++u) {
            if (empty) {
              if (u == g.u0 || u % kBlockEdge == 0) empty->RayRuns(g, u, v, &runs);
            } else {
              runs.assign(1, SampleRun{0, n});
            }
            double r = 0, gr = 0, b = 0, a = 0;
            for (const SampleRun& run : runs) {
              const uint16_t* s = vox + g.FirstSample(u, v) +
                                  step * static_cast<int64_t>(run.begin);
              uint32_t i = run.begin;
              for (; i < run.end && a < stop; ++i, s += step) {
                const double* t = &table[4 * uint64_t{*s}];
                const double w = t[3] * (1.0 - a);
                r += t[0] * w;
                gr += t[1] * w;
                b += t[2] * w;
                a += w;
              }
              count += i - run.begin;
              if (a >= stop) break;
            }
            double* o = &res.real.data[(uint64_t{v} * g.width + u) * 4];
            o[0] = r;
            o[1] = gr;
            o[2] = b;
            o[3] = a;
          }
          visited += count;
        });
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = visited;
    res.stats.seconds = Seconds(start);
    return res;
  }
};

}  // namespace

std::unique_ptr<Renderer> MakeSoftwareRenderer() {
  return std::make_unique<SoftwareRenderer>();
}
std::unique_ptr<Renderer> MakeMaximumRenderer() {
  return std::make_unique<MaximumRenderer>();
}

}  // namespace vrc::host
