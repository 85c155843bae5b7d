// SPDX-License-Identifier: MIT
// The software engines: the bit-exact fixed-point one and "maximum".
//
// The fixed-point engine has three paths, the best the machine has (or the
// one VRC_SOFTWARE_ISA names): AVX-512, AVX2 and a scalar loop. All share
// out their work on the process's thread pool (host/core/thread_pool.h).
//
// AVX-512 (below, "the band engine") walks 32 rays at once: 8 neighbours
// along u in each of 4 image rows, two 16-lane registers, and orders its
// reads so that every direction costs the same (the paper's x direction was
// slowest because of the cache): along y and z a band of rows takes every
// tile's next block layer before the next layer, so neighbouring tiles use a
// cache line while it is in L1; along x, where rays are contiguous, each
// tile goes through, its rays' samples transposed in registers. It asks for
// the cache lines it needs next itself.
//
// AVX2 walks rays eight at a time: eight neighbours along u, aligned to 8,
// advance one sample together, one 32-bit lane a ray. Along y and z the
// eight voxels of a step are neighbours in memory (u runs along x); along x
// each ray is contiguous, so eight rays' next eight samples are loaded and
// transposed in registers.
//
// An aligned group of eight along u (an AVX2 group, a row of a band tile)
// lies in one block of host/core/empty_space.h, so empty-space skipping is
// decided once a group and block, and the early stop at A = ONE once every
// eight samples.
//
// The paths live in software_scalar.cc, software_avx2.cc and
// software_avx512.cc; "maximum" in software_maximum.cc.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "host/engines/software/software_internal.h"
#include "host/engines/software/software_shade.h"

namespace vrc::host {

namespace {

using software::Job;
using software::ParallelRows;

#if VRC_HAVE_X86

enum class Isa { kScalar, kAvx2, kAvx512 };

// The best the machine has, or what VRC_SOFTWARE_ISA (scalar, avx2, avx512)
// or VRC_SOFTWARE_SCALAR=1 ask for, to cross-check the engines.
Isa ChooseIsa() {
  static const Isa isa = [] {
    __builtin_cpu_init();
    const bool avx2 = __builtin_cpu_supports("avx2") != 0;
    const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") &&
                        __builtin_cpu_supports("avx512bw");
    Isa best = avx512 ? Isa::kAvx512 : avx2 ? Isa::kAvx2 : Isa::kScalar;
    const char* force = std::getenv("VRC_SOFTWARE_SCALAR");
    if (force && *force && std::strcmp(force, "0") != 0) return Isa::kScalar;
    const char* want = std::getenv("VRC_SOFTWARE_ISA");
    if (want && std::strcmp(want, "scalar") == 0) return Isa::kScalar;
    if (want && std::strcmp(want, "avx2") == 0 && avx2) return Isa::kAvx2;
    if (want && std::strcmp(want, "avx512") == 0 && avx512) return Isa::kAvx512;
    return best;
  }();
  return isa;
}

#else

enum class Isa { kScalar };
Isa ChooseIsa() { return Isa::kScalar; }

#endif  // VRC_HAVE_X86

// Renders the rows of `j` on the pool; the number of samples composited.
uint64_t RenderRows(const Job& j, const RenderParams& p) {
  const RayGeometry& g = *j.g;
#if VRC_HAVE_X86
  const Isa isa = ChooseIsa();
  if (isa == Isa::kAvx512) {
    return j.shade ? software::Avx512ShadeRows(j, p) : software::Avx512Rows(j, p);
  }
#endif
  // Rows handed out kBandRows at a time, as AVX-512's (Avx512ShadeRows says
  // why), each run's count added once.
  std::atomic<uint64_t> visited{0};
  const uint32_t rows = g.v1 - g.v0, kRun = software::kBandRows;
  ParallelRows((rows + kRun - 1) / kRun, p, j.out->transposed(), [&](uint32_t k) {
    thread_local std::vector<SampleRun> runs;
    uint64_t n = 0;
    for (uint32_t i = k * kRun; i < std::min(rows, (k + 1) * kRun); ++i) {
#if VRC_HAVE_X86
      if (isa == Isa::kAvx2) {
        n += j.shade ? software::Avx2ShadeRow(j, g.v0 + i, runs)
                     : software::Avx2Row(j, g.v0 + i, runs);
        continue;
      }
#endif
      n += software::ScalarRow(j, g.v0 + i, runs);
    }
    visited += n;
  });
  return visited;
}

// The lanes a view renders in: those of the instruction set chosen.
software::ViewPath ViewLanes() {
  switch (ChooseIsa()) {
#if VRC_HAVE_X86
    case Isa::kAvx512: return software::ViewPath::kAvx512;
    case Isa::kAvx2: return software::ViewPath::kAvx2;
#endif
    default: return software::ViewPath::kScalar;
  }
}

class SoftwareRenderer : public Renderer {
 public:
  std::string name() const override { return "software"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    return Render(vol, map, params, nullptr);
  }

 private:
  // `turn`: a view along an axis's --dir render, written straight into the
  // view's image (RenderAlongAxis).
  RenderResult Render(const Volume& vol, const MapTable& map, const RenderParams& params,
                      const AxisTurn* turn) {
    const RenderParams p = Validate(vol, map, params);
    // The pool's threads start (or wake) while this thread builds the
    // render's tables, and wait for the bands awake (a fresh process's
    // first render would wait for them later).
    const ThreadsAwake awake(p.threads);
    // Shading, gradient opacity and MIP / MinIP: the one dispatch point of
    // issue 28's modes. The scalar rays (software_shaded.cc) on the scalar
    // ISA and for volumes the vector paths' 32-bit lanes cannot address;
    // else the vector paths, through the same fronts as the unshaded
    // composite (their j.shade set).
    if ((p.shaded() || p.mode != RenderMode::kComposite) &&
        (ChooseIsa() == Isa::kScalar || !software::VectorShadeFits(vol))) {
      return software::RenderShaded(vol, map, p);
    }
    if (p.view) {
      // Along an axis the samples are voxels: the --dir path, image turned.
      std::optional<RenderResult> axis = RenderAlongAxis(
          vol, p, [&](const RenderParams& dir, const AxisTurn* t) {
            return Render(vol, map, dir, t);
          });
      if (axis) return std::move(*axis);
      return software::RenderView(vol, map, p, ViewLanes());
    }
    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.accum = turn ? AccumImage(turn->width, turn->height, p.datapath.bits)
                     : AccumImage(g.width, g.height, p.datapath.bits);
    software::PixelOut out;
    out.data = res.accum.data.data();
    if (turn) {
      out.base = turn->base;
      out.sx = turn->sx;
      out.sy = turn->sy;
    } else {
      out.sy = g.width;
    }
    Job j;
    j.g = &g;
    j.lut = map.entries().data();
    j.vox = vol.data();
    j.dp = p.datapath;
    j.out = &out;
    const EarlyStop stop = StopRule(p);
    j.stop = stop.at;
    res.stats.lossy = stop.lossy;
    const bool mode = p.mode != RenderMode::kComposite;
    // A MIP reads every sample along an axis (a stream: software_avx2.cc),
    // unless only its picture is wanted: then the rows (AVX2's ModeRowSkip,
    // AVX-512's ModeRowSkip16; the scalar rays' MipAxisRow alike) leave out
    // the blocks whose voxels all lie in the map's transparent bottom
    // (MinIP: top), the blocks ModeSkipMap's map makes empty.
    RenderParams q = p;
    std::shared_ptr<const MapTable> mode_map;
    if (mode && p.skip && !p.want_values) {
      mode_map = ModeSkipMap(map, p.mode, nullptr);
    }
    if (mode) q.skip = mode_map != nullptr;
    const Skipping skipping = MakeSkipping(vol, mode_map ? *mode_map : map, q);
    software::ShadeJob shade;
    if (mode || p.shaded()) {
      shade = software::MakeShadeJob(vol, p);
      j.shade = &shade;
      if (mode && !mode_map) {
        res.values.assign(uint64_t{g.width} * g.height, 0);
        shade.values = res.values.data();
        shade.values_width = g.width;
      }
    }
    // A MIP keeps transparent samples: the map's empty blocks do not skip
    // (ModeSkipMap's do, above).
    j.empty = skipping.empty.get();
    uint64_t visited = 0;
    if ((mode && !mode_map) || !skipping.AllEmpty()) visited = RenderRows(j, p);
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = visited;
    res.stats.seconds = software::Seconds(start);
    return res;
  }
};

}  // namespace

const char* SoftwareIsaName() {
#if VRC_HAVE_X86
  switch (ChooseIsa()) {
    case Isa::kAvx512: return "avx512";
    case Isa::kAvx2: return "avx2";
    case Isa::kScalar: break;
  }
#endif
  return "scalar";
}

bool CpuHasIsa(const std::string& isa) {
  if (isa == "scalar") return true;
#if VRC_HAVE_X86
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") != 0;
  if (isa == "avx2") return avx2;
  if (isa == "avx512") {
    return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
  }
#endif
  return false;
}

std::unique_ptr<Renderer> MakeSoftwareRenderer() {
  return std::make_unique<SoftwareRenderer>();
}

}  // namespace vrc::host
