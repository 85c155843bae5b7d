// SPDX-License-Identifier: MIT
#include "host/core/shade_options.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "host/core/atomic_file.h"
#include "host/core/error.h"
#include "host/core/strings.h"

namespace vrc::host {

namespace {

// The most bytes a gradient-opacity CSV may have (256 rows of a few
// characters, with room for comments).
constexpr size_t kMaxCsvBytes = 1 << 20;

bool Number(const std::string& s, double* out) {
  const std::string t = Trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(*out);
}

// `n` comma-separated finite numbers, or a UsageError naming the option.
std::vector<double> Numbers(const std::string& s, size_t n, const std::string& option,
                            const std::string& shape) {
  const std::vector<std::string> f = SplitCommas(s);
  std::vector<double> v(n);
  bool ok = f.size() == n;
  for (size_t i = 0; ok && i < n; ++i) ok = Number(f[i], &v[i]);
  if (!ok) {
    throw UsageError(option + " '" + s + "': expected " + shape + " (" + std::to_string(n) +
                     " finite numbers)");
  }
  return v;
}

std::vector<uint8_t> Table(uint32_t (*fg)(uint32_t m)) {
  std::vector<uint8_t> t(kMagEntries);
  for (uint32_t m = 0; m < kMagEntries; ++m) t[m] = static_cast<uint8_t>(fg(m));
  return t;
}

uint32_t Edges(uint32_t m) { return std::min<uint32_t>(128, 4 * m); }
uint32_t Strong(uint32_t m) { return m < 16 ? 0 : std::min<uint32_t>(128, 2 * (m - 16)); }
uint32_t Soft(uint32_t m) { return std::min<uint32_t>(128, 64 + 2 * m); }

Vec3 Neg(const Vec3& a) { return {-a[0], -a[1], -a[2]}; }

}  // namespace

std::array<double, 2> ParseLight(const std::string& s, const std::string& option) {
  const std::vector<double> v = Numbers(s, 2, option, "AZ,EL in degrees");
  return {v[0], v[1]};
}

Material ParseMaterial(const std::string& s, const std::string& option) {
  const std::vector<double> v = Numbers(s, 4, option, "ka,kd,ks,p");
  static const char* kNames[3] = {"ka", "kd", "ks"};
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] >= 0 && v[i] <= 1)) {
      throw UsageError(option + " '" + s + "': " + kNames[i] + " " + Num(v[i], 6) +
                       " must be in 0 .. 1");
    }
  }
  if (!(v[3] >= 1 && v[3] <= 128)) {
    throw UsageError(option + " '" + s + "': p " + Num(v[3], 6) + " must be in 1 .. 128");
  }
  Material m;
  m.ka = v[0];
  m.kd = v[1];
  m.ks = v[2];
  m.p = v[3];
  return m;
}

std::string MaterialText(const Material& m) {
  return Num(m.ka, 6) + "," + Num(m.kd, 6) + "," + Num(m.ks, 6) + "," + Num(m.p, 6);
}

const std::vector<std::string>& GradientOpacityPresets() {
  static const std::vector<std::string> names = {"none", "edges", "strong", "soft"};
  return names;
}

std::vector<uint8_t> GradientOpacityPreset(const std::string& name, const std::string& option) {
  if (name == "none") return {};
  if (name == "edges") return Table(Edges);
  if (name == "strong") return Table(Strong);
  if (name == "soft") return Table(Soft);
  std::string list;
  for (const std::string& n : GradientOpacityPresets()) list += (list.empty() ? "" : ", ") + n;
  throw UsageError(option + " '" + name + "': not a preset (" + list +
                   ") or a .csv file of M,factor rows");
}

std::vector<uint8_t> LoadGradientOpacityCsv(const std::string& path) {
  const std::string text = ReadFile(path, kMaxCsvBytes);
  std::vector<int> fg(kMagEntries, -1);
  std::vector<int> line_of(kMagEntries, 0);
  size_t pos = 0;
  int line_no = 0;
  bool data_seen = false;
  while (pos < text.size()) {
    const size_t eol = text.find('\n', pos);
    std::string line =
        text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    ++line_no;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (!data_seen && Lower(line) == "m,factor") {
      data_seen = true;
      continue;
    }
    data_seen = true;
    const std::vector<std::string> f = SplitCommas(line);
    if (f.size() != 2) {
      throw FileError(where, "columns", std::to_string(f.size()),
                      "expected 2 (M,factor): '" + line.substr(0, 60) + "'");
    }
    double m = 0, factor = 0;
    if (!Number(f[0], &m) || m != std::floor(m) || m < 0 || m > 255) {
      throw FileError(where, "M", "'" + Trim(f[0]).substr(0, 40) + "'",
                      "expected a whole number 0 .. 255");
    }
    const int mi = static_cast<int>(m);
    if (fg[mi] >= 0) {
      throw FileError(where, "M", std::to_string(mi),
                      "repeats line " + std::to_string(line_of[mi]));
    }
    if (!Number(f[1], &factor)) {
      throw FileError(where, "factor", "'" + Trim(f[1]).substr(0, 40) + "'",
                      "expected a number 0 .. 1");
    }
    if (!(factor >= 0 && factor <= 1)) {
      throw FileError(where, "factor", Trim(f[1]).substr(0, 40), "must be in 0 .. 1");
    }
    fg[mi] = static_cast<int>(std::floor(128 * factor + 0.5));
    line_of[mi] = line_no;
  }
  for (uint32_t m = 0; m < kMagEntries; ++m) {
    if (fg[m] < 0) {
      throw FileError(path, "M", std::to_string(m),
                      "missing (every M from 0 to 255 needs a row M,factor)");
    }
  }
  std::vector<uint8_t> out(kMagEntries);
  for (uint32_t m = 0; m < kMagEntries; ++m) out[m] = static_cast<uint8_t>(fg[m]);
  return out;
}

std::vector<uint8_t> GradientOpacityTable(const std::string& value, const std::string& option) {
  if (!EndsWithNoCase(value, ".csv")) return GradientOpacityPreset(value, option);
  // The table is the option's value: a CSV with a hole, a factor above one
  // or one that cannot be read is a bad option (exit 2), its line naming
  // the option, then the file, line, field and value as the file error does.
  try {
    return LoadGradientOpacityCsv(value);
  } catch (const UsageError&) {
    throw;
  } catch (const Error& e) {
    throw UsageError(option + ": " + e.what());
  }
}

ShadeRequest ParseShadeRequest(const ShadeText& t) {
  ShadeRequest r;
  r.shade = t.shade;
  r.mode = t.mode.empty() ? RenderMode::kComposite : ParseRenderMode(t.mode, "--mode");
  if (!t.light.empty()) r.light = ParseLight(t.light);
  if (!t.material.empty()) r.material = ParseMaterial(t.material);
  r.two_sided = t.two_sided;
  if (!t.shade) {
    if (!t.light.empty()) throw UsageError("--light '" + t.light + "': needs --shade");
    if (!t.material.empty()) throw UsageError("--material '" + t.material + "': needs --shade");
    if (t.two_sided) throw UsageError("--two-sided: needs --shade");
  }
  const bool extreme = r.mode != RenderMode::kComposite;
  const std::string mode = std::string("--mode ") + RenderModeName(r.mode);
  if (extreme && t.shade) {
    throw UsageError("--shade: not with " + mode + " (a MIP or MinIP is not shaded)");
  }
  if (!t.gradient_opacity.empty()) {
    if (extreme) {
      throw UsageError("--gradient-opacity '" + t.gradient_opacity + "': not with " + mode);
    }
    r.fg = GradientOpacityTable(t.gradient_opacity);
    r.gradient_opacity = t.gradient_opacity;
  }
  if (extreme && t.ert_threshold != 0) {
    throw UsageError("--ert-threshold " + Num(t.ert_threshold, 6) + ": not with " + mode +
                     " (a MIP ray never stops early)");
  }
  return r;
}

std::array<double, 3> LightFromAngles(double az, double el, const Vec3& up,
                                      const std::string& option) {
  return Neg(FrameFromAngles(az, el, up, option).d);
}

std::shared_ptr<const ShadeSetup> MakeShadeSetup(const ShadeRequest& r, const Volume& vol,
                                                 const ViewChoice& req, bool aspect) {
  if (!r.active()) return nullptr;
  auto s = std::make_shared<ShadeSetup>();
  s->shade = r.shade;
  s->material = r.material;
  s->two_sided = r.two_sided;
  s->gradient_opacity = r.fg;
  const bool basis = req.kind == ViewChoice::Kind::kBasis;
  if (aspect && !basis) {
    for (int a = 0; a < 3; ++a) s->spacing[a] = vol.spacing[a];
  }
  if (r.shade && r.light) {
    const double az = (*r.light)[0], el = (*r.light)[1];
    switch (req.kind) {
      case ViewChoice::Kind::kNamed:
        s->light = Neg(InVoxelAxes(FrameFromAngles(az, el, {0, 0, 1}, "--light"),
                                   vol.orientation)
                           .d);
        break;
      case ViewChoice::Kind::kBasis: {
        const Q16Vec& v = req.basis.v;
        s->light = LightFromAngles(az, el, {-double(v[0]), -double(v[1]), -double(v[2])});
        break;
      }
      case ViewChoice::Kind::kNone:
      case ViewChoice::Kind::kAngles:
        s->light = LightFromAngles(az, el, req.up ? *req.up : DefaultUp(vol));
        break;
    }
  }
  return s;
}

bool EngineShades(const std::string& engine, const std::string& core) {
  return engine == "software" || engine == "maximum" ||
         ((engine == "systemc" || engine == "rtl") && (core == "improved" || core == "raycast"));
}

bool EngineHasMode(const std::string& /*engine*/, RenderMode /*mode*/) { return true; }

void CheckEngineFits(const ShadeRequest& r, const std::string& engine, const std::string& core) {
  if (!EngineHasMode(engine, r.mode)) {
    throw UsageError(std::string("--mode ") + RenderModeName(r.mode) + ": the " + engine +
                     " engine renders composite only");
  }
  if (!r.active() || EngineShades(engine, core)) return;
  const std::string option =
      r.shade ? "--shade" : "--gradient-opacity '" + r.gradient_opacity + "'";
  throw UsageError(option + ": the " + engine + " engine's core " + core +
                   " has no shading stage (--core improved or raycast of --engine rtl or systemc has one; "
                   "or --engine software)");
}

void AddShadeJson(const ShadeRequest& r, const ShadeSetup* setup,
                  const std::array<double, 3>& viewer, nlohmann::json& j) {
  using nlohmann::json;
  j["mode"] = RenderModeName(r.mode);
  j["shade"] = r.shade;
  if (r.shade) {
    json light;
    light["headlight"] = !r.light.has_value();
    light["az"] = r.light ? json((*r.light)[0]) : json(nullptr);
    light["el"] = r.light ? json((*r.light)[1]) : json(nullptr);
    light["direction"] = setup && setup->light ? *setup->light : viewer;
    j["light"] = light;
    j["material"] = {{"ka", r.material.ka}, {"kd", r.material.kd},
                     {"ks", r.material.ks}, {"p", r.material.p}};
  } else {
    j["light"] = nullptr;
    j["material"] = nullptr;
  }
  j["two_sided"] = r.shade && r.two_sided;
  j["gradient_opacity"] = r.fg.empty() ? "none" : r.gradient_opacity;
}

}  // namespace vrc::host
