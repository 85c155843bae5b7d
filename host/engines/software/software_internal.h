// SPDX-License-Identifier: MIT
// What the software engine's paths (software_scalar.cc, software_avx2.cc,
// software_avx512.cc) and its front (software_renderer.cc) share. Each
// vector path is compiled for its instruction set by function attributes
// (VRC_AVX2, VRC_AVX512), not by per-file flags, so that the same binary
// runs on any x86-64 and picks the best path at run time.
#ifndef VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_INTERNAL_H_
#define VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_INTERNAL_H_

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define VRC_HAVE_X86 1
#define VRC_AVX2 __attribute__((target("avx2")))
#define VRC_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline
#else
#define VRC_HAVE_X86 0
#endif

#include "host/core/empty_space.h"
#include "host/core/gradient_volume.h"
#include "host/engines/renderer.h"
#include "host/core/thread_pool.h"

namespace vrc::host::software {

struct ShadeJob;  // software_shade.h: shading and the MIP modes

constexpr uint32_t kLanes = 8;  // rays a group; divides kBlockEdge
static_assert(kBlockEdge % kLanes == 0, "a group must lie in one block");
constexpr uint32_t kBandRows =
    4;  // rows of an AVX-512 band; divides kBlockEdge
static_assert(kBlockEdge % kBandRows == 0, "a band must lie in one block row");

// Runs body(i) for i in [0, count) on the shared pool, reporting progress
// (the fraction of indices done) from the calling thread.
template <typename Body>
inline void ParallelItems(uint32_t count, const RenderParams& p, Body body) {
  const std::function<void(uint32_t)> run = body;
  std::function<void(uint32_t)> done;
  if (p.progress) {
    done = [&](uint32_t d) {
      if (d % 16 == 0 || d == count) p.progress(static_cast<double>(d) / count);
    };
  }
  ParallelFor(count, p.threads, run, done);
  if (p.progress) p.progress(1.0);
}

// Where a --dir render's pixels go: pixel (u, v) at element 4 (base + u sx
// + v sy) of `data`. Its own image (sx 1, sy its width), or, for a view
// along an axis (RenderAlongAxis's AxisTurn), the view's image, turned as
// it is written.
struct PixelOut {
  uint16_t* data = nullptr;
  int64_t base = 0, sx = 1, sy = 0;
  // Whether a row of the render is a column of the image (its pixels
  // apart in memory, a column's next to each other).
  bool transposed() const { return sy == 1 || sy == -1; }
  void set(uint32_t u, uint32_t v, const Accum& a) const {
    uint16_t* p = data + 4 * (base + sx * int64_t{u} + sy * int64_t{v});
    p[0] = static_cast<uint16_t>(a.r);
    p[1] = static_cast<uint16_t>(a.g);
    p[2] = static_cast<uint16_t>(a.b);
    p[3] = static_cast<uint16_t>(a.a);
  }
};

// The bands of a render on two threads or more, handed out in two runs from
// the image's middle, one a side: the first thread to take one goes up from
// the middle, the second down (and so on, alternately), and a thread whose
// side has run out takes the other's next. So each thread's next band is
// the neighbour of its last, which read much the same voxels (still in its
// core's L2, as on one thread below), and both end on the light bands at
// the edges. (From the middle out in one list, each thread's bands jumped
// from one side of the middle to the other.)
class BandSides {
 public:
  explicit BandSides(uint32_t bands)
      : id_(++Ids()), up_(static_cast<int64_t>(bands / 2) - 1), down_(bands / 2), end_(bands) {}
  // Called once for each of the bands in all (by ParallelFor's bodies).
  uint32_t Next() {
    thread_local uint64_t job = 0;
    thread_local bool up = false;
    if (job != id_) {
      job = id_;
      up = sides_.fetch_add(1) % 2 == 0;
    }
    std::lock_guard<std::mutex> lock(mu_);
    if ((up && up_ >= 0) || down_ >= end_) return static_cast<uint32_t>(up_--);
    return static_cast<uint32_t>(down_++);
  }

 private:
  static std::atomic<uint64_t>& Ids() {
    static std::atomic<uint64_t> ids{0};
    return ids;
  }
  const uint64_t id_;
  std::atomic<uint32_t> sides_{0};
  std::mutex mu_;
  int64_t up_, down_, end_;
};

// Runs body(i) for i in [0, count) as ParallelItems does; where `sides`,
// the items in BandSides's order, each thread a run of its own: the rows or
// bands of a --dir render whose image is written transposed (PixelOut's
// |sy| = 1, a view along an axis), where a row is a column of the view's
// image, so that rows handed out in turn would put the two threads' pixels
// into the same cache lines (a band of four rows is 32 bytes of a column).
template <typename Body>
inline void ParallelRows(uint32_t count, const RenderParams& p, bool sides, Body body) {
  if (!sides || ResolveThreads(p.threads) < 2) {
    ParallelItems(count, p, body);
    return;
  }
  BandSides order(count);
  ParallelItems(count, p, [&](uint32_t) { body(order.Next()); });
}

// What every group of a fixed-point render shares.
struct Job {
  const RayGeometry* g = nullptr;
  const uint32_t* lut = nullptr;
  const uint16_t* vox = nullptr;
  Datapath dp;
  uint32_t stop = 0;  // a ray stops once A >= stop (ONE + 1: never)
  const EmptySpace* empty = nullptr;
  const PixelOut* out = nullptr;
  const ShadeJob* shade = nullptr;  // shading or a MIP mode (else null)
};

// The lanes of group `ug` (its first u, a multiple of kLanes) inside the
// box, as a bit mask.
inline uint32_t ValidLanes(const RayGeometry& g, uint32_t ug) {
  uint32_t m = 0;
  for (uint32_t l = 0; l < kLanes; ++l) {
    if (ug + l >= g.u0 && ug + l < g.u1) m |= 1u << l;
  }
  return m;
}

// The runs of a group: those of the empty-space structure, or the whole ray.
inline void GroupRuns(const Job& j, uint32_t ug, uint32_t v,
                      std::vector<SampleRun>* runs) {
  if (j.empty) {
    j.empty->RayRuns(*j.g, ug, v, runs);
  } else {
    runs->assign(1, SampleRun{0, j.g->samples_per_ray()});
  }
}

inline double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

#if VRC_HAVE_X86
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
#endif

// What every row of a fixed-point render of any view shares.
struct ViewJob {
  const ViewRays* rays = nullptr;
  const uint32_t* lut = nullptr;
  Datapath dp;
  uint32_t stop = 0;  // a ray stops once A >= stop (ONE + 1: never)
  AccumImage* out = nullptr;
  const ShadeJob* shade = nullptr;  // shading or a MIP mode (else null)
  // The vector paths add their rows' inside samples here (null: not asked).
  std::atomic<uint64_t>* inside = nullptr;
  // The skipping the vector paths look up (rays->skip(), or null where it
  // would not pay: RenderView).
  const ViewSkip* skip = nullptr;
  // The composite paths read lut[min(max(s, lut_lo), lut_hi)]: the same
  // entry (LutSpan), from a table small enough for the L1 cache.
  uint32_t lut_lo = 0, lut_hi = UINT32_MAX;
  // Every value v <= clear_lo or >= clear_hi has an entry of opacity 0
  // (LutSpan; -1 and INT32_MAX: no such value).
  int32_t clear_lo = -1, clear_hi = INT32_MAX;
  // Finer than skip's blocks, for cutting the rays' clear ends (AVX-512,
  // where the blocks are not looked up; null: none).
  const struct ClearCells* cells = nullptr;
  // The volume bricked (VolumeBricks), read by the AVX-512 composite stream
  // instead of the volume where set (RenderView: BricksFor).
  const struct VolumeBricks* bricks = nullptr;
};

// The volume in cells of 4^3 voxels, a byte each: not 0 (clear) where every
// value from the least to the greatest voxel a sample in the cell reads
// (the cell and a voxel more on the + side, 5^3) lies in one of the
// table's clear ends (LutSpan's span: below lut_lo or above lut_hi where
// that entry's opacity is 0), so that each of its samples changes nothing.
// A clear cell's byte is its radius: the Chebyshev distance in cells to
// the nearest cell that is not clear (1 .. kMaxCellRadius; the cells
// outside the volume count as clear), so that every cell within radius - 1
// of it is clear and a ray leaps over the cube of them in one step
// (TrimRays), as over ViewSkip's blocks.
constexpr uint32_t kCellEdge = 4;  // voxels a cell's edge (a power of 2; 2 was slower)
constexpr uint8_t kMaxCellRadius = 7;
struct ClearCells {
  std::vector<uint8_t> flag;  // x fastest; 4 bytes of padding after
  uint32_t nx = 0, nxy = 0;   // cells a row, a slice
};
// The radii of *cells from its flags (0: not clear, else clear), the cells
// cx x cy x cz: three passes over the cells, one an axis (some 40 us for the
// walnut's). BuildClearCells and BuildBlocksAndCells leave the flags 1; the
// render takes the radii only where it cuts by the cells (RenderView).
void CellRadii(uint32_t cx, uint32_t cy, uint32_t cz, ClearCells* cells);

// The least lo and the greatest hi such that every entry below lo equals
// entry lo and every entry above hi equals entry hi: clamping a value to
// lo .. hi reads the same entry. The walnut's automatic map (65536 entries,
// visible over 4084 .. 11264) keeps 7181 of them, 28 KB instead of 256.
// And the table's clear ends: the greatest clear_lo such that the entries
// 0 .. clear_lo all have opacity 0 (-1: none), the least clear_hi such that
// those from clear_hi on do (INT32_MAX: none).
// The runs are found sixteen entries a step (a block whose bits under
// `mask` all equal v's, then entry by entry): the walnut's automatic table
// has 58,000 entries in them, 25 us a render one at a time.
// The least i in [a, b) whose entry differs from v under `mask` (b: none).
inline uint32_t RunUp(const uint32_t* e, uint32_t a, uint32_t b, uint32_t v, uint32_t mask) {
  for (; a + 16 <= b; a += 16) {
    uint32_t diff = 0;
    for (int k = 0; k < 16; ++k) diff |= (e[a + k] ^ v) & mask;
    if (diff != 0) break;
  }
  while (a < b && ((e[a] ^ v) & mask) == 0) ++a;
  return a;
}
// The greatest i in [a, b) whose entry differs from v under `mask`, plus 1
// (a: none).
inline uint32_t RunDown(const uint32_t* e, uint32_t a, uint32_t b, uint32_t v, uint32_t mask) {
  for (; b >= a + 16; b -= 16) {
    uint32_t diff = 0;
    for (int k = 1; k <= 16; ++k) diff |= (e[b - k] ^ v) & mask;
    if (diff != 0) break;
  }
  while (b > a && ((e[b - 1] ^ v) & mask) == 0) --b;
  return b;
}
inline void LutSpan(const std::vector<uint32_t>& lut, ViewJob* j) {
  const uint32_t n = static_cast<uint32_t>(lut.size());
  if (n == 0) return;
  const uint32_t* e = lut.data();
  // a: the last of the leading run equal to entry 0 (from 1 on, below b's
  // start); b: the first of the trailing run equal to entry n - 1 (above a).
  const uint32_t a = RunUp(e, 1, n, e[0], ~0u) - 1;
  const uint32_t b = std::max(a, RunDown(e, a, n - 1, e[n - 1], ~0u));
  j->lut_lo = a;
  j->lut_hi = b;
  // The leading entries of opacity 0, then the trailing ones above them.
  const uint32_t opacity = 0xffu << 24;
  const int64_t lo = static_cast<int64_t>(RunUp(e, 0, n, 0, opacity)) - 1;
  const int64_t hi = RunDown(e, static_cast<uint32_t>(lo + 1), n, 0, opacity);
  j->clear_lo = static_cast<int32_t>(lo);
  j->clear_hi = hi == n ? INT32_MAX : static_cast<int32_t>(hi);
}

// Renders a view (params.view) in fixed point: the front of the software
// engine's view paths (software_view.cc).
// The lanes a view renders in: one ray at a time, eight (AVX2) or sixteen
// (AVX-512).
enum class ViewPath { kScalar, kAvx2, kAvx512 };
RenderResult RenderView(const Volume& vol, const MapTable& map, const RenderParams& p,
                        ViewPath path);
// Image row j of a view, one ray at a time; the samples composited.
uint64_t ViewRowScalar(const ViewJob& j, uint32_t row);
#if VRC_HAVE_X86
// Rows row .. row + kViewBandRows - 1 (those in the image), eight
// neighbouring rays at a time in AVX2 lanes, the band's rows kViewChunk
// samples at a time in turn.
constexpr uint32_t kViewBandRows = 8;
constexpr int64_t kViewChunk = 16;
uint64_t ViewBandAvx2(const ViewJob& j, uint32_t row);
// The same rows sixteen rays at a time in AVX-512 lanes
// (software_view_avx512.cc).
uint64_t ViewBandAvx512(const ViewJob& j, uint32_t row);
// For tests: the rays of that band as the AVX-512 stream lists them
// (j.rays with a ViewSkip; j.cells or null) after it cut each one to its
// kept samples (TrimRays), in the list's order: each ray's pixel (u | v <<
// 16) and its first and last sample k left. Returns the samples cut off
// the rays' starts and the rays that left (TrimRays' count).
struct TrimmedRay {
  uint32_t pixel = 0;
  int64_t first = 0, last = 0;
  int32_t p[3] = {0, 0, 0};  // the point the stream starts from (Q16, 32 bits)
};
uint64_t TrimBandAvx512(const ViewJob& j, uint32_t row, std::vector<TrimmedRay>* out);
// The least and greatest voxel each ClearCells cell's samples read (the
// cell and a voxel more on the + side), x fastest: the volume's alone, so a
// caller that renders one volume many times builds them once (RenderView
// keeps them while the caller's params.blocks live). Built in AVX-512 F and
// BW on `threads`.
struct CellRanges {
  CellRanges() = default;
  CellRanges(const Volume& vol, int threads);
  std::array<uint32_t, 3> dims = {0, 0, 0};
  uint32_t cx = 0, cy = 0, cz = 0;  // cells per axis
  std::vector<uint16_t> lo, hi;
};
// A copy of the volume in bricks of kBrickEdge^3 cells (2^3 of the
// skipping's 8^3 blocks), each stored as kBrickSide^3 voxels, x fastest (the
// cells and
// a voxel more on the + side: 0 past the volume's edge), kBrickStride voxels
// a brick, brick (bx, by, bz) at ((bz * n[1] + by) * n[0] + bx) *
// kBrickStride: so that a cell's eight voxels are two x pairs in each of
// four rows kBrickSide and kBrickSide^2 apart, all in one brick, and the
// 64-byte lines a ray reads are more nearly cubes than a row's 32 voxels
// (docs/NUMERICS.md, "The volume in bricks"). The AVX-512 composite stream
// reads it instead of the volume where RenderView gives one (BricksFor).
// 16 (1.2 times the volume's bytes) gained a little more than 8 (1.44) and
// 32 (1.1) on the walnut.
constexpr uint32_t kBrickEdge = 16;
constexpr uint32_t kBrickSide = kBrickEdge + 1;
constexpr uint32_t kBrickStride =  // whole 64-byte lines
    (kBrickSide * kBrickSide * kBrickSide + 31) / 32 * 32;
constexpr uint64_t kBricksAtMostBytes = uint64_t{64} << 20;
struct VolumeBricks {
  std::array<uint32_t, 3> dims = {0, 0, 0};  // the volume's
  std::array<uint32_t, 3> n = {0, 0, 0};     // bricks per axis
  uint64_t size = 0;                          // voxels, kBrickStride a brick
  std::unique_ptr<uint16_t[]> store;          // 64 bytes of slack to align
  const uint16_t* data() const { return voxels; }
  // The index of the voxel at (x, y, z) of the cell there (x, y, z below
  // the volume's dims): (x + 1, y, z) is the next one.
  uint64_t Index(uint32_t x, uint32_t y, uint32_t z) const {
    return ((uint64_t{z / kBrickEdge} * n[1] + y / kBrickEdge) * n[0] + x / kBrickEdge) *
               kBrickStride +
           x % kBrickEdge + kBrickSide * (y % kBrickEdge) +
           kBrickSide * kBrickSide * (z % kBrickEdge);
  }
  const uint16_t* voxels = nullptr;
};
// The bricks' bytes for a volume of these dims.
uint64_t BrickBytes(const std::array<uint32_t, 3>& dims);
// The volume's bricks, built on p.threads: those of the last render whose
// caller passed the same params.blocks (as CellRangesFor), else built and
// kept with them; null (the stream reads the volume) where the caller keeps
// no blocks, the bricks would pass kBricksAtMostBytes, the volume's points
// do not fit 32-bit lanes, or VRC_VIEW_BRICKS=never. VRC_VIEW_BRICKS=always
// builds them for a render whose caller keeps no blocks too (tests, A/B).
std::shared_ptr<const VolumeBricks> BricksFor(const Volume& vol, const RenderParams& p);
// The volume's min-max blocks (host/core/empty_space.h) and its cell
// ranges in one pass over it, slab by slab on `threads`: for a render whose
// caller keeps no blocks, which would otherwise read the volume twice.
// With `ends` (a job after LutSpan), also its ClearCells, in the same pass
// (BuildClearCells' flags, which would be one more serial loop over them).
struct BlocksAndCells {
  std::shared_ptr<const MinMaxBlocks> blocks;
  std::shared_ptr<const CellRanges> cells;
  std::shared_ptr<ClearCells> clear;  // null without `ends`; flags 1, no radii
};
BlocksAndCells BuildBlocksAndCells(const Volume& vol, int threads,
                                   const ViewJob* ends = nullptr);
// j's ClearCells (after LutSpan) from the volume's cell ranges.
void BuildClearCells(const CellRanges& r, const ViewJob& j, ClearCells* out);
// The cells of a MIP (MinIP: !max) of the picture at a view with skipping
// (the AVX-512 stream's ModeLanes), ClearCells' 4^3 voxels, a word each, x
// fastest (*cnx a row, *cnxy a slice), four of padding: in a block `skip`
// skips (the blocks of ModeSkipMap's map), that block's radius (the low
// five bits, no voxel read); in any other, kModeCellBits where every voxel
// its samples read (the cell and a voxel more on the + side) lies in j's
// clear ends (LutSpan of that map), and in the top 16 bits the greatest of
// them (MinIP: 65535 less the least), so that a sample there cannot change
// a ray's m (the stream's, MinIP 65535 less it) of at least that
// (docs/DATAPATH.md "MIP and MinIP", skipping by value). On `threads`.
constexpr uint32_t kModeCellBits = 63;  // a block's radius or a clear cell (32)
void BuildModeCells(const Volume& vol, const ViewSkip& skip, const ViewJob& j,
                    bool max, int threads, std::vector<uint32_t>* out,
                    uint32_t* cnx, uint32_t* cnxy);
#endif

// The paths: the samples composited of row v (band vb: rows vb .. vb +
// kBandRows - 1, AVX-512), written into j.out.
uint64_t ScalarRow(const Job& j, uint32_t v, std::vector<SampleRun>& runs);
#if VRC_HAVE_X86
uint64_t Avx2Row(const Job& j, uint32_t v, std::vector<SampleRun>& runs);
// Every band of the render on the pool (p.threads, p.progress).
uint64_t Avx512Rows(const Job& j, const RenderParams& p);
#endif

// ------------------------------------------------ shading and MIP (issue 28)
// docs/DATAPATH.md "Shading" in software_shaded.cc, one ray at a time: the
// reference any vector path of these modes must equal. Every fixed-point
// engine's shaded sample is ShadedSample; every MIP ray is a MipRay.

// What every ray of a shaded or MIP render shares.
struct ShadedJob {
  const Volume* vol = nullptr;
  const uint32_t* lut = nullptr;
  Datapath dp;
  uint32_t stop = 0;  // composite: a ray stops once A >= stop
  RenderMode mode = RenderMode::kComposite;
  ShadeStage stage;                      // composite: the shading stage
  const GradientVolume* grad = nullptr;  // composite: the voxels' gradients
  // Composite along an axis: skipping; MIP along an axis, the picture
  // alone: the blocks of ModeSkipMap's map (values null).
  const EmptySpace* empty = nullptr;
  const MinMaxBlocks* blocks = nullptr;  // MIP along an axis: skipping by value
  const NeighbourBounds* bounds = nullptr;  // MIP at an angle: the same
  bool skip = false;                     // MIP: skipping and the stop at m = top
  uint32_t top = 0;                      // 2^r - 1
  AccumImage* out = nullptr;
  std::vector<uint16_t>* values = nullptr;  // MIP: m per pixel (null: not wanted)
};

// One shaded composite sample: entry `e` of the sample's value, its
// gradient from grad() (asked for only when the entry is visible: a
// transparent entry stays transparent shaded, a no-op in both roundings).
template <typename GradFn>
inline void ShadedSample(const ShadedJob& j, Accum& a, uint32_t e, GradFn&& grad) {
  if (EntryA(e) == 0) return;
  j.dp.Sample(a, j.stage.Entry(e, grad()));
}

// A MIP (max) or MinIP (!max) ray's m so far.
struct MipRay {
  bool max = true;
  bool seen = false;  // any inside sample yet
  uint32_t m = 0;
  void Take(uint32_t s) {
    if (!seen || (max ? s > m : s < m)) m = s;
    seen = true;
  }
  // Nothing after can change m (m = 2^r - 1, MinIP: 0).
  bool Done(uint32_t top) const { return seen && m == (max ? top : 0u); }
  // A neighbourhood whose values lie in lo .. hi cannot change m.
  bool CannotChange(uint32_t lo, uint32_t hi) const {
    return seen && (max ? hi <= m : lo >= m);
  }
  // The ray's accumulators: one sample of m's entry on a cleared ray
  // (cleared when it had no inside sample).
  Accum Result(const Datapath& dp, const uint32_t* lut) const {
    Accum a;
    if (seen) dp.Sample(a, lut[m]);
    return a;
  }
};

// Row v of an axis render, composite shaded; the samples composited.
uint64_t ShadedAxisRow(const ShadedJob& j, const RayGeometry& g, uint32_t v,
                       std::vector<SampleRun>& runs);
// Row v of an axis render, MIP / MinIP; the samples read.
uint64_t MipAxisRow(const ShadedJob& j, const RayGeometry& g, uint32_t v);
// Row `row` of a view, composite shaded (rays: opacity skipping) or MIP.
uint64_t ShadedViewRow(const ShadedJob& j, const ViewRays& rays, uint32_t row);
uint64_t MipViewRow(const ShadedJob& j, const ViewGeometry& geo, uint32_t row);
// A render with params.shaded() or a mode other than composite, every ray
// through the rows above.
RenderResult RenderShaded(const Volume& vol, const MapTable& map, const RenderParams& p);

}  // namespace vrc::host::software

#endif  // VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_INTERNAL_H_
