// SPDX-License-Identifier: MIT
#include "host/parallel/sweep.h"

#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "host/core/datapath.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/shade_options.h"
#include "host/core/view.h"
#include "host/engines/registry.h"
#include "host/engines/rtl/rtl_engine.h"

namespace vrc::host {

namespace {

using nlohmann::json;

template <typename T>
void ReadList(const json& j, const char* field, const std::string& file, std::vector<T>* out) {
  if (!j.contains(field)) return;
  const json& v = j[field];
  const std::string what = file + ": " + field;
  if (!v.is_array()) throw Error(what + " " + v.dump() + ": expected a list");
  if (v.empty()) throw Error(what + " []: an empty list makes an empty product: no case");
  out->clear();
  for (const json& x : v) {
    if constexpr (std::is_same_v<T, int>) {
      if (!x.is_number_integer()) throw Error(what + " " + x.dump() + ": expected whole numbers");
      // Read wide, so that 2^32 + 12 is not taken for 12: the range is checked
      // where the options' is (ExpandSweep).
      const int64_t n = x.is_number_unsigned() && x.get<uint64_t>() > uint64_t{INT64_MAX}
                            ? INT64_MAX
                            : x.get<int64_t>();
      if (n < kMinBits || n > kMaxBits) {
        throw Error(what + " " + x.dump() + ": must be " + std::to_string(kMinBits) + " .. " +
                    std::to_string(kMaxBits));
      }
      out->push_back(static_cast<int>(n));
    } else {
      if (!x.is_string()) throw Error(what + " " + x.dump() + ": expected strings");
      out->push_back(x.get<std::string>());
    }
  }
}

bool ParseN(const std::string& s, uint32_t* n) {
  if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  *n = static_cast<uint32_t>(std::stoul(s));
  return *n >= 2 && *n <= 1024;
}

void CheckVolume(const std::string& v, const std::string& where) {
  if (IsGeneratorSpec(v)) return;
  if (v.find(':') != std::string::npos && !std::filesystem::exists(v)) {
    throw Error(where + ": volumes \"" + v +
                "\": not a file, nor a generator sphere:N, onion:N, marschner-lobb:N or "
                "blobs:N:SEED (N 2 .. 1024)");
  }
  if (!std::filesystem::exists(v)) throw Error(where + ": volumes \"" + v + "\": no such file");
}

// The deepest nesting of `text`'s arrays and objects (strings skipped), and
// the byte where it is first reached: checked before the parser, whose
// recursion a deep nesting would overflow.
size_t NestingDepth(const std::string& text, size_t* at) {
  size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) {
        deepest = depth;
        *at = i;
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

// a * b, held at the limit past it (no overflow).
uint64_t TimesAtMost(uint64_t a, uint64_t b, uint64_t limit) {
  if (a == 0 || b == 0) return 0;
  return a > limit / b ? limit + 1 : a * b;
}

// Whether a shade entry shades (or weights by gradient opacity): "off" and
// one of gradient opacity none alone do not. An entry that does not parse
// counts as shading (ExpandSweep refuses it before any case is made).
bool ShadeActive(const std::string& spec) {
  try {
    return ParseShadeRequest(ParseShadeSpec(spec, "shades")).active();
  } catch (const Error&) {
    return true;
  }
}

// Whether fault `f` can strike a case of `core` in `mode`: the improved
// core's stage registers (fd, fs, ag, rs) only its composited samples, its m
// only a MIP / MinIP ray; an accumulator any (an entry that does not parse
// fits: ExpandSweep refuses it).
bool FaultFits(const std::string& f, const std::string& core, const std::string& mode) {
  if (f == "none") return true;
  FaultSpec spec;
  try {
    spec = ParseFaultSpec(f, "faults");
  } catch (const Error&) {
    return true;
  }
  if (FaultRegIsRaycast(spec.reg)) return core == "raycast";
  if (!FaultRegIsStage(spec.reg)) return true;
  return core == "improved" && (spec.reg == 'm') == (mode != "composite");
}

// The (shade, mode, skip, termination) tuples of the product a case of
// fault `f` runs on an engine's core (ExpandSweep's `add`).
uint64_t CasePairs(const Sweep& s, const std::string& engine, const std::string& core,
                   const std::string& f) {
  const uint64_t exact = static_cast<uint64_t>(
      std::count(s.terminations.begin(), s.terminations.end(), std::string("exact")));
  uint64_t n = 0;
  for (const std::string& sh : s.shades) {
    const bool active = ShadeActive(sh);
    for (const std::string& m : s.modes) {
      const bool composite = m == "composite";
      if (!EngineHasMode(engine, composite ? RenderMode::kComposite : RenderMode::kMip)) continue;
      if (active && (!composite || !EngineShades(engine, core))) continue;
      n += FaultFits(f, core, m) ? (composite ? s.terminations.size() : exact) : 0;
    }
  }
  return n * s.skips.size();
}

// The orientations a case of an engine's core has (the ray-casting core's
// --dir renders are the views of their axes placed in the face).
uint64_t Orients(const Sweep& s, const std::string&) {
  return std::max<uint64_t>(s.dirs.size() + s.views.size(), 1);
}

}  // namespace

ShadeText ParseShadeSpec(const std::string& spec, const std::string& where) {
  ShadeText t;
  if (spec == "off") return t;
  const std::string what = where + " \"" + spec + "\"";
  bool seen[5] = {false, false, false, false, false};
  size_t pos = 0;
  while (pos <= spec.size()) {
    size_t plus = spec.find('+', pos);
    if (plus == std::string::npos) plus = spec.size();
    const std::string term = spec.substr(pos, plus - pos);
    pos = plus + 1;
    const size_t eq = term.find('=');
    const std::string key = term.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : term.substr(eq + 1);
    static const char* kKeys[5] = {"on", "two-sided", "light", "material", "go"};
    int k = 0;
    while (k < 5 && key != kKeys[k]) ++k;
    if (k == 5 || (k < 2) != (eq == std::string::npos) || (k >= 2 && value.empty())) {
      throw Error(what + ": term '" + term +
                  "': expected off, or terms on, two-sided, light=AZ,EL, "
                  "material=ka,kd,ks,p, go=PRESET|FILE.csv joined by +");
    }
    if (seen[k]) throw Error(what + ": '" + key + "' twice");
    seen[k] = true;
    switch (k) {
      case 0: t.shade = true; break;
      case 1: t.two_sided = true; break;
      case 2: t.light = value; break;
      case 3: t.material = value; break;
      default: t.gradient_opacity = value; break;
    }
  }
  return t;
}

double ParseTermination(const std::string& t, const std::string& where) {
  if (t == "exact") return 0;
  double x = 0;
  size_t used = 0;
  try {
    x = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != t.size() || !(x > 0 && x <= 1)) {
    throw Error(where + " \"" + t +
                "\": expected exact or a lossy threshold in (0, 1] (as --ert-threshold)");
  }
  return x;
}

uint64_t CountCases(const Sweep& s) {
  constexpr uint64_t kCap = uint64_t{1} << 62;
  uint64_t per_volume_map = 0;
  for (const std::string& e : s.engines) {
    for (const std::string& c : e == "rtl" ? s.cores : std::vector<std::string>{"single"}) {
      uint64_t n = TimesAtMost(s.bits.size(), s.roundings.size(), kCap);
      n = TimesAtMost(n, Orients(s, c), kCap);
      uint64_t pairs = 0;  // over the faults: each with the pairs it fits
      for (const std::string& f : e == "rtl" ? s.faults : std::vector<std::string>{"none"}) {
        pairs = std::min(pairs + CasePairs(s, e, c, f), kCap + 1);
      }
      n = TimesAtMost(n, pairs, kCap);
      per_volume_map = std::min(per_volume_map + n, kCap + 1);
    }
  }
  return TimesAtMost(TimesAtMost(s.volumes.size(), s.maps.size(), kCap), per_volume_map, kCap);
}

std::string Case::Id() const {
  return volume + "|" + map + "|" + engine + "|" + core + "|" + std::to_string(bits) + "|" +
         rounding + "|" + (view.empty() ? dir : "view:" + view) + "|" + fault +
         (shade == "off" ? "" : "|shade:" + shade) + (mode == "composite" ? "" : "|mode:" + mode) +
         (skip == "on" ? "" : "|skip:" + skip) +
         (termination == "exact" ? "" : "|ert:" + termination);
}

bool IsGeneratorSpec(const std::string& s) {
  const size_t c = s.find(':');
  if (c == std::string::npos) return false;
  const std::string kind = s.substr(0, c), rest = s.substr(c + 1);
  uint32_t n = 0;
  if (kind == "blobs") {
    const size_t c2 = rest.find(':');
    return c2 != std::string::npos && ParseN(rest.substr(0, c2), &n) && !rest.substr(c2 + 1).empty() &&
           rest.substr(c2 + 1).find_first_not_of("0123456789") == std::string::npos &&
           rest.size() - c2 - 1 <= 9;
  }
  return (kind == "sphere" || kind == "onion" || kind == "marschner-lobb") && ParseN(rest, &n);
}

Sweep ParseSweep(const std::string& text, const std::string& file) {
  size_t at = 0;
  const size_t depth = NestingDepth(text, &at);
  if (depth > kMaxSweepDepth) {
    throw Error(file + ": nested " + std::to_string(depth) + " levels deep (byte " +
                std::to_string(at) + "): a sweep is an object of lists, at most " +
                std::to_string(kMaxSweepDepth) + " levels");
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(file + ": not JSON (byte " + std::to_string(e.byte) + ")");
  }
  if (!j.is_object()) throw Error(file + ": expected an object of lists");
  static const char* kFields[] = {"volumes",   "maps",  "engines", "cores",
                                  "bits",      "roundings", "dirs", "views",
                                  "faults",    "shades", "modes",   "skips",
                                  "terminations"};
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* f : kFields) known = known || key == f;
    if (!known) {
      throw Error(file + ": unknown field \"" + key +
                  "\" (volumes, maps, engines, cores, bits, roundings, dirs, views, faults, "
                  "shades, modes, skips, terminations)");
    }
  }
  Sweep s;
  ReadList(j, "volumes", file, &s.volumes);
  ReadList(j, "maps", file, &s.maps);
  ReadList(j, "engines", file, &s.engines);
  ReadList(j, "cores", file, &s.cores);
  ReadList(j, "bits", file, &s.bits);
  ReadList(j, "roundings", file, &s.roundings);
  ReadList(j, "dirs", file, &s.dirs);
  ReadList(j, "views", file, &s.views);
  ReadList(j, "faults", file, &s.faults);
  ReadList(j, "shades", file, &s.shades);
  ReadList(j, "modes", file, &s.modes);
  ReadList(j, "skips", file, &s.skips);
  ReadList(j, "terminations", file, &s.terminations);
  if (s.volumes.empty()) throw Error(file + ": volumes: missing (a list of files or generators)");
  return s;
}

std::vector<Case> ExpandSweep(const Sweep& s, const std::string& where) {
  if (s.volumes.empty()) throw Error(where + ": volumes: none given");
  // The size first, before any list is walked or any case made.
  const uint64_t count = CountCases(s);
  if (count > kMaxSweepCases) {
    throw Error(where + ": " + (count > (uint64_t{1} << 62) ? "over 2^62" : std::to_string(count)) +
                " cases: above the limit of " + std::to_string(kMaxSweepCases) +
                " a sweep (split it, or shorten its lists)");
  }
  for (int b : s.bits) {
    if (b < kMinBits || b > kMaxBits) {
      throw Error(where + ": bits " + std::to_string(b) + ": must be " +
                  std::to_string(kMinBits) + " .. " + std::to_string(kMaxBits));
    }
  }
  for (const std::string& v : s.volumes) CheckVolume(v, where);
  for (const std::string& m : s.maps) {
    if (m != "auto" && !std::filesystem::exists(m)) {
      throw Error(where + ": maps \"" + m + "\": no such file (or auto)");
    }
  }
  for (const std::string& e : s.engines) {
    if (e != "rtl" && e != "systemc" && e != "software") {
      throw Error(where + ": engines \"" + e +
                  "\": expected rtl, systemc or software (an engine with fixed-point "
                  "accumulators to check against the software engine)");
    }
  }
  AsFileError([&] {
    for (const std::string& d : s.dirs) ParseDirection(d, where + ": dirs");
    for (const std::string& w : s.views) ParseView(w, where + ": views");
  });
  // The orientations: a direction, or a view (dir empty).
  std::vector<std::pair<std::string, std::string>> orients;
  for (const std::string& d : s.dirs) orients.emplace_back(d, "");
  for (const std::string& w : s.views) orients.emplace_back("", w);
  if (orients.empty()) orients.emplace_back("+z", "");
  for (const std::string& f : s.faults) {
    if (f != "none") ParseFaultSpec(f, where + ": faults");
  }
  // Each shade entry and mode as the options they stand for (a bad
  // gradient-opacity CSV names its file and line).
  std::vector<bool> shades_active;
  for (const std::string& sh : s.shades) {
    const ShadeText t = ParseShadeSpec(sh, where + ": shades");
    try {
      shades_active.push_back(AsFileError([&] { return ParseShadeRequest(t); }).active());
    } catch (const Error& e) {
      throw Error(where + ": shades \"" + sh + "\": " + e.what());
    }
  }
  for (const std::string& m : s.modes) AsFileError([&] { ParseRenderMode(m, where + ": modes"); });
  for (const std::string& k : s.skips) {
    if (k != "on" && k != "off") {
      throw Error(where + ": skips \"" + k + "\": expected on or off");
    }
  }
  for (const std::string& t : s.terminations) ParseTermination(t, where + ": terminations");
  // Every width, rounding, core and engine through the registry, as render
  // would take them: a width without a model is refused here.
  for (const std::string& e : s.engines) {
    for (int b : s.bits) {
      for (const std::string& r : s.roundings) {
        for (const std::string& c : e == "rtl" ? s.cores : std::vector<std::string>{"single"}) {
          EngineRequest req;
          req.engine = e;
          req.bits = b;
          req.rounding = r;
          req.core = c;
          req.strict = true;
          try {
            ResolveEngine(req);
          } catch (const Error& x) {
            throw Error(where + ": engines \"" + e + "\" with bits " + std::to_string(b) +
                        ", rounding \"" + r + "\", core \"" + c + "\": " + x.what());
          }
        }
      }
    }
  }
  std::vector<Case> cases;
  // One case of the product, or none for a pair that cannot run: shading
  // and MIP exclude each other, and shading needs the stage.
  const auto add = [&](Case k, size_t si, const std::string& mode) {
    if (!EngineHasMode(k.engine, ParseRenderMode(mode, "modes"))) return;
    if (shades_active[si] && (mode != "composite" || !EngineShades(k.engine, k.core))) return;
    if (!FaultFits(k.fault, k.core, mode)) return;
    k.shade = s.shades[si];
    k.mode = mode;
    for (const std::string& skip : s.skips) {
      for (const std::string& t : s.terminations) {
        if (t != "exact" && mode != "composite") continue;
        k.index = static_cast<int>(cases.size());
        k.skip = skip;
        k.termination = t;
        cases.push_back(k);
      }
    }
  };
  for (const std::string& v : s.volumes)
    for (const std::string& m : s.maps)
      for (const std::string& e : s.engines)
        for (const std::string& c : e == "rtl" ? s.cores : std::vector<std::string>{"single"})
          for (int b : s.bits)
            for (const std::string& r : s.roundings)
              for (const auto& [d, w] : orients)
                for (const std::string& f : e == "rtl" ? s.faults : std::vector<std::string>{"none"}) {
                  if (f != "none") {
                    const FaultSpec fs = ParseFaultSpec(f, "faults");
                    const int width = FaultRegBits(fs.reg, b);
                    if (fs.bit >= width) {
                      throw Error(where + ": faults \"" + f + "\": bit outside the " +
                                  std::to_string(width) + "-bit register (bits " +
                                  std::to_string(b) + ")");
                    }
                    if (FaultRegIsStage(fs.reg) && fs.kind != FaultSpec::Kind::kFlip) {
                      throw Error(where + ": faults \"" + f + "\": register " +
                                  FaultRegName(fs.reg) + " takes flips only");
                    }
                    if ((fs.reg == 'O' || fs.reg == 'L' || fs.reg == 'E') &&
                        fs.kind == FaultSpec::Kind::kFlip) {
                      throw Error(where + ": faults \"" + f + "\": register " +
                                  FaultRegName(fs.reg) + " takes stuck bits only");
                    }
                  }
                  Case k;
                  k.volume = v;
                  k.map = m;
                  k.engine = e;
                  k.core = c;
                  k.bits = b;
                  k.rounding = r;
                  k.dir = d;
                  k.view = w;
                  k.fault = f;
                  for (size_t si = 0; si < s.shades.size(); ++si) {
                    for (const std::string& mode : s.modes) add(k, si, mode);
                  }
                }
  return cases;
}

}  // namespace vrc::host
