// SPDX-License-Identifier: MIT
#include "host/cli/volume_args.h"

#include <algorithm>
#include <cstdio>

#include "host/core/error.h"
#include "host/core/view_fit.h"

namespace vrc::cli {

ChosenMap LoadMapOrAuto(const std::string& map_path, const host::Volume& vol,
                        const std::string& volume_name, host::RenderMode mode) {
  ChosenMap c;
  c.path = map_path;
  if (!map_path.empty()) {
    c.map = host::LoadVmt(map_path);
    c.map.CheckFits(vol.bits(), map_path, volume_name);
    return c;
  }
  c.automatic = true;
  c.map = host::AutoMap(vol, &c.window);
  if (mode != host::RenderMode::kComposite) host::MakeOpaqueForMip(&c.map);
  c.values = host::ValueMappingOf(vol);
  std::fprintf(stderr, "vrc: no --map: gray over %s of %s\n",
               host::WindowText(c.window, host::ValueMappingOf(vol)).c_str(), volume_name.c_str());
  return c;
}

void AddMapJson(const ChosenMap& m, nlohmann::json& j) {
  j["map"] = m.automatic ? std::string("auto") : m.path;
  if (m.automatic) {
    j["window"] = {m.window.lo, m.window.hi};
    // The same edges in the file's values (int16 signed, scaling applied).
    auto value = [&](uint32_t stored) {
      const double x = m.values.Value(stored);
      return m.values.whole ? nlohmann::json(static_cast<int64_t>(x)) : nlohmann::json(x);
    };
    j["window_values"] = {value(m.window.lo), value(m.window.hi)};
    j["window_method"] = m.window.method;
  } else {
    j["window"] = nullptr;
  }
}

void AspectStretch(const host::Volume& v, host::Direction dir, double* sx,
                   double* sy) {
  host::SpacingStretch(v, dir, sx, sy);
}

}  // namespace vrc::cli
