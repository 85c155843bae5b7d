// SPDX-License-Identifier: MIT
// Scenes of the ray-casting core's tests (the rtl engine's,
// tests/host/engines/rtl/rc_rtl_test.cc, and the systemc engine's,
// tests/systemc/raycast_board_test.cc): blobs in an empty field and a map
// transparent over the field, so that skipping and early termination both
// have work.
#ifndef VRC_TESTS_HOST_RC_UTIL_H_
#define VRC_TESTS_HOST_RC_UTIL_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/map_table.h"
#include "host/core/volume.h"
#include "host/engines/renderer.h"
#include "tests/host/test_util.h"

namespace vrc::test {

// A few blobs in an empty field: whole blocks of zeros (skipped under a map
// transparent at the bottom), dense matter where rays stop.
inline host::Volume RcBlobs(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz,
                            int bits) {
  host::Volume v(nx, ny, nz, bits);
  const double top = v.max_value();
  struct Blob { double x, y, z, r; };
  std::vector<Blob> blobs;
  for (int i = 0; i < 3; ++i) {
    blobs.push_back({double(rng() % nx), double(rng() % ny), double(rng() % nz),
                     2.5 + rng() % 5});
  }
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        double f = 0;
        for (const Blob& b : blobs) {
          const double d = std::sqrt((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) +
                                     (z - b.z) * (z - b.z));
          f = std::max(f, 1.0 - d / b.r);
        }
        if (f > 0) f = std::min(1.0, f + 0.2 * (rng() % 100) / 100.0);
        v.at(x, y, z) = static_cast<uint16_t>(f * top);
      }
    }
  }
  return v;
}

// Transparent below a third of the range (the empty field), random above,
// with opacity 128 often (rays reach ONE).
inline host::MapTable RcBlobMap(std::mt19937& rng, int bits) {
  host::MapTable m = RandomMap(rng, bits);
  for (uint32_t i = 0; i < m.size() / 3; ++i) m.set_entry(i, host::PackEntry(rng() % 256, 9, 9, 0));
  return m;
}

// A uniform double in lo .. hi (100001 steps).
inline double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (rng() % 100001) / 100000.0;
}

// Each pixel's samples as host/core composites them, row by row:
// ViewRays::Walk (with skipping as `params` say), stopping where StopRule
// says.
inline std::vector<uint32_t> RcHostSamples(const host::Volume& vol, const host::MapTable& map,
                                           const host::RenderParams& params) {
  const host::RenderParams p = host::Validate(vol, map, params);
  const host::ViewSetup view = host::MakeViewSetup(vol, map, p);
  const uint32_t stop = host::StopRule(p).at;
  std::vector<uint32_t> out(uint64_t{view.geo->width()} * view.geo->height());
  for (uint32_t j = 0; j < view.geo->height(); ++j) {
    for (uint32_t i = 0; i < view.geo->width(); ++i) {
      host::Accum a;
      out[uint64_t{j} * view.geo->width() + i] = view.rays->Walk(i, j, [&](uint16_t v) {
        p.datapath.Sample(a, map.entry(v));
        return a.a < stop;
      });
    }
  }
  return out;
}

}  // namespace vrc::test

#endif  // VRC_TESTS_HOST_RC_UTIL_H_
