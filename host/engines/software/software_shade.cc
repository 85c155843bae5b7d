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
