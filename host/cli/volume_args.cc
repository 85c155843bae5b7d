#include "host/cli/volume_args.h"

#include <algorithm>
#include <cstdio>

#include "host/error.h"

namespace vrc::cli {

ChosenMap LoadMapOrAuto(const std::string& map_path, const host::Volume& vol,
                        const std::string& volume_name) {
  ChosenMap c;
  c.path = map_path;
  if (!map_path.empty()) {
    c.map = host::LoadVmt(map_path);
    c.map.CheckFits(vol.bits(), map_path, volume_name);
    return c;
  }
  c.automatic = true;
  c.map = host::AutoMap(vol, &c.window);
  std::fprintf(stderr, "vrc: no --map: gray over %s of %s\n",
               host::WindowText(c.window).c_str(), volume_name.c_str());
  return c;
}

void AddMapJson(const ChosenMap& m, nlohmann::json& j) {
  j["map"] = m.automatic ? std::string("auto") : m.path;
  if (m.automatic) {
    j["window"] = {m.window.lo, m.window.hi};
    j["window_method"] = m.window.method;
  } else {
    j["window"] = nullptr;
  }
}

void AspectStretch(const host::Volume& v, host::Direction dir, double* sx,
                   double* sy) {
  const double su = v.spacing[dir.u_axis()], sv = v.spacing[dir.v_axis()];
  const double fine = std::min(su, sv);
  *sx = su / fine;
  *sy = sv / fine;
  if (*sx > 64 || *sy > 64) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "spacing %g x %g: the picture would be stretched %gx; "
                  "use --no-aspect",
                  su, sv, std::max(*sx, *sy));
    throw host::Error(buf);
  }
}

}  // namespace vrc::cli
