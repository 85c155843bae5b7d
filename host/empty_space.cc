#include "host/empty_space.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace vrc::host {

namespace {

// Element-wise min and max of one row into the running row extrema; written
// plainly so that the compiler vectorizes it (the AVX2 clone runs 16 voxels
// an instruction where the machine has it).
__attribute__((target_clones("avx2", "default"))) void MinMaxRow(
    const uint16_t* row, uint32_t n, uint16_t* mn, uint16_t* mx) {
  for (uint32_t x = 0; x < n; ++x) {
    const uint16_t v = row[x];
    mn[x] = v < mn[x] ? v : mn[x];
    mx[x] = v > mx[x] ? v : mx[x];
  }
}

}  // namespace

MinMaxBlocks::MinMaxBlocks(const Volume& vol, int threads) : dims_(vol.dims()) {
  for (int a = 0; a < 3; ++a) nb_[a] = (dims_[a] + kBlockEdge - 1) / kBlockEdge;
  minmax_.assign(uint64_t{nb_[0]} * nb_[1] * nb_[2] * 2, 0);
  if (minmax_.empty()) return;
  const uint32_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
  // One block row (all bx of one by, bz) at a time: running extrema along x
  // over its up to 64 voxel rows, then reduced eight x at a time.
  auto slab = [&](uint32_t bz, std::vector<uint16_t>& mn,
                  std::vector<uint16_t>& mx) {
    for (uint32_t by = 0; by < nb_[1]; ++by) {
      std::fill(mn.begin(), mn.end(), uint16_t{0xffff});
      std::fill(mx.begin(), mx.end(), uint16_t{0});
      const uint32_t z1 = std::min(nz, (bz + 1) * kBlockEdge);
      const uint32_t y1 = std::min(ny, (by + 1) * kBlockEdge);
      for (uint32_t z = bz * kBlockEdge; z < z1; ++z) {
        for (uint32_t y = by * kBlockEdge; y < y1; ++y) {
          MinMaxRow(vol.data() + vol.Index(0, y, z), nx, mn.data(), mx.data());
        }
      }
      for (uint32_t bx = 0; bx < nb_[0]; ++bx) {
        const uint32_t x0 = bx * kBlockEdge, x1 = std::min(nx, x0 + kBlockEdge);
        uint16_t lo = 0xffff, hi = 0;
        for (uint32_t x = x0; x < x1; ++x) {
          lo = std::min(lo, mn[x]);
          hi = std::max(hi, mx[x]);
        }
        const uint64_t i = Index(bx, by, bz);
        minmax_[2 * i] = lo;
        minmax_[2 * i + 1] = hi;
      }
    }
  };
  int n = threads > 0 ? threads
                      : static_cast<int>(std::thread::hardware_concurrency());
  n = std::clamp<int>(n, 1, static_cast<int>(nb_[2]));
  std::atomic<uint32_t> next{0};
  auto worker = [&]() {
    std::vector<uint16_t> mn(nx), mx(nx);
    for (uint32_t bz; (bz = next.fetch_add(1)) < nb_[2];) slab(bz, mn, mx);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

VisibleCount::VisibleCount(const MapTable& map) : count_(map.size() + 1, 0) {
  for (uint32_t v = 0; v < map.size(); ++v) {
    count_[v + 1] = count_[v] + (EntryA(map.entry(v)) > 0 ? 1 : 0);
  }
}

EmptySpace::EmptySpace(const MinMaxBlocks& blocks, const MapTable& map)
    : blocks_(&blocks), empty_(blocks.count(), 0) {
  const VisibleCount visible(map);
  const uint32_t top = map.size() - 1;
  for (uint64_t i = 0; i < empty_.size(); ++i) {
    // Values at or above the table's size never occur (the loader refuses
    // them); clamping keeps a corrupt volume from reading past the count.
    const uint32_t lo = std::min<uint32_t>(blocks.min(i), top);
    const uint32_t hi = std::min<uint32_t>(blocks.max(i), top);
    empty_[i] = visible.AnyVisible(lo, hi) ? 0 : 1;
    empty_count_ += empty_[i];
  }
}

void EmptySpace::RayRuns(const RayGeometry& g, uint32_t u, uint32_t v,
                         std::vector<SampleRun>* runs) const {
  runs->clear();
  const int ka = g.dir.axis, ua = g.dir.u_axis(), va = g.dir.v_axis();
  std::array<uint32_t, 3> b{};
  b[ua] = u / kBlockEdge;
  b[va] = v / kBlockEdge;
  // Walk the blocks in k order and convert each visible k-range to indices.
  const uint32_t kb0 = g.k0 / kBlockEdge, kb1 = (g.k1 - 1) / kBlockEdge;
  for (uint32_t kb = kb0; kb <= kb1; ++kb) {
    b[ka] = kb;
    if (Empty(b[0], b[1], b[2])) continue;
    const uint32_t lo = std::max(g.k0, kb * kBlockEdge);
    const uint32_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);
    SampleRun r = g.dir.negative ? SampleRun{g.k1 - hi, g.k1 - lo}
                                 : SampleRun{lo - g.k0, hi - g.k0};
    runs->push_back(r);
  }
  if (g.dir.negative) std::reverse(runs->begin(), runs->end());
  // Merge neighbours.
  size_t w = 0;
  for (size_t i = 0; i < runs->size(); ++i) {
    if (w > 0 && (*runs)[w - 1].end == (*runs)[i].begin) {
      (*runs)[w - 1].end = (*runs)[i].end;
    } else {
      (*runs)[w++] = (*runs)[i];
    }
  }
  runs->resize(w);
}

uint64_t EmptySpace::RunSamples(const std::vector<SampleRun>& runs) {
  uint64_t s = 0;
  for (const SampleRun& r : runs) s += r.end - r.begin;
  return s;
}

}  // namespace vrc::host
