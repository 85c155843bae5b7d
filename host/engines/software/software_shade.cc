// SPDX-License-Identifier: MIT
// The job of a shaded or MIP / MinIP render (software_shade.h).
#include "host/engines/software/software_shade.h"

#include <algorithm>
#include <memory>
#include <mutex>
#include <vector>

namespace vrc::host::software {

namespace {

bool SameSetup(const ShadeSetup& a, const ShadeSetup& b) {
  return a.shade == b.shade && a.light == b.light && a.material.ka == b.material.ka &&
         a.material.kd == b.material.kd && a.material.ks == b.material.ks &&
         a.material.p == b.material.p && a.two_sided == b.two_sided &&
         a.spacing == b.spacing && a.gradient_opacity == b.gradient_opacity;
}

// The last tables built, for the setup and viewer they were built for.
struct TableMemo {
  std::mutex mu;
  ShadeSetup setup;
  std::array<double, 3> viewer = {0, 0, 0};
  std::shared_ptr<const ShadeTables> tables;
};

std::shared_ptr<const ShadeTables> Tables(const ShadeSetup& s,
                                          const std::array<double, 3>& viewer) {
  static TableMemo memo;
  {
    std::lock_guard<std::mutex> lock(memo.mu);
    if (memo.tables && memo.viewer == viewer && SameSetup(memo.setup, s)) {
      return memo.tables;
    }
  }
  auto t = std::make_shared<const ShadeTables>(MakeShadeTables(s, viewer));
  std::lock_guard<std::mutex> lock(memo.mu);
  memo.setup = s;
  memo.viewer = viewer;
  memo.tables = t;
  return t;
}

}  // namespace

std::shared_ptr<const MapTable> ModeSkipMap(const MapTable& map, RenderMode mode,
                                            uint32_t* clear_out) {
  const std::vector<uint32_t>& e = map.entries();
  const size_t n = e.size();
  const bool minip = mode == RenderMode::kMinip;
  // The values from the bottom (MinIP: top) of the table on whose entries
  // the opacity is 0.
  size_t clear = 0;
  while (clear < n && (e[minip ? n - 1 - clear : clear] >> 24) == 0) ++clear;
  if (clear_out) *clear_out = static_cast<uint32_t>(clear);
  if (clear == 0) return nullptr;
  static std::mutex mu;
  static std::shared_ptr<const MapTable> kept;
  static bool kept_minip = false;
  static size_t kept_clear = 0;
  std::lock_guard<std::mutex> lock(mu);
  if (kept && kept->bits() == map.bits() && kept_minip == minip && kept_clear == clear) {
    return kept;
  }
  auto out = std::make_shared<MapTable>(map.bits());
  for (size_t v = 0; v < n; ++v) {
    const bool skipped = minip ? v >= n - clear : v < clear;
    out->set_entry(static_cast<uint32_t>(v), skipped ? 0u : PackEntry(0, 0, 0, 1));
  }
  kept = out;
  kept_minip = minip;
  kept_clear = clear;
  return kept;
}

ShadeJob MakeShadeJob(const Volume& vol, const RenderParams& p) {
  ShadeJob s;
  s.mode = p.mode;
  s.vol = &vol;
  s.mag_shift = 2 * (vol.bits() - 8);
  if (p.mode != RenderMode::kComposite) return s;  // no tables: nothing is shaded
  if (p.shade && p.shade->active()) {
    const std::shared_ptr<const ShadeTables> t = Tables(*p.shade, ViewerDirection(p));
    s.dir = t->shade;
    s.mag = t->gradient_opacity;
    s.reflect.assign(t->reflect.begin(), t->reflect.end());
    s.fg.assign(t->fg.begin(), t->fg.end());
  } else {
    s.reflect.assign(kDirEntries, kFactorOne << 8);
    s.fg.assign(kMagEntries, kFactorOne);
  }
  s.reflect.push_back(0);
  s.fg.push_back(0);
  return s;
}

}  // namespace vrc::host::software
