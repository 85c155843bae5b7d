// SPDX-License-Identifier: MIT
#include "host/serve/shading.h"

#include <cfloat>
#include <string>
#include <utility>
#include <vector>

#include "host/core/error.h"
#include "host/core/strings.h"
#include "host/serve/paths.h"
#include "host/serve/server.h"

namespace vrc::host::serve {

namespace {

// The command line's option names as the viewer's fields.
const std::pair<const char*, const char*> kFieldOfOption[] = {
    {"--gradient-opacity", "gradient_opacity"},
    {"--two-sided", "two_sided"},
    {"--ert-threshold", "ert_threshold"},
    {"--material", "material"},
    {"--light", "light"},
    {"--shade", "shade"},
    {"--mode", "mode"},
    {"--engine", "engine"},
    {"--core", "core"}};

// `text` with each option spelled as the viewer's field.
std::string AsFields(std::string text) {
  for (const auto& [option, field] : kFieldOfOption) {
    for (size_t at = text.find(option); at != std::string::npos;
         at = text.find(option, at)) {
      text.replace(at, std::string(option).size(), field);
    }
  }
  return text;
}

// The reason of a shared parser's message about `option`, after "OPTION
// 'TEXT': " (TEXT the value it was given) or "OPTION: ".
std::string ReasonOf(const std::string& message, const std::string& option,
                     const std::string& text) {
  for (const std::string& head :
       {option + " '" + text + "': ", option + ": "}) {
    if (message.rfind(head, 0) == 0) return message.substr(head.size());
  }
  return message;
}

}  // namespace

ShadeFields ParseShadeFields(const std::filesystem::path& root, Fields& f) {
  ShadeFields s;
  ShadeText& t = s.text;
  std::vector<std::pair<std::string, std::string>> given;  // field, JSON value
  auto note = [&](const std::string& field) {
    if (const json* v = f.Get(field)) given.emplace_back(field, Dumped(*v));
  };
  for (const char* field : {"mode", "shade", "light", "material", "two_sided",
                            "gradient_opacity"}) {
    note(field);
  }
  s.given = !given.empty();
  const std::string mode = f.String("mode", "");
  if (!mode.empty() && mode != "composite") t.mode = mode;
  t.shade = f.Bool("shade", false);
  t.two_sided = f.Bool("two_sided", false);
  if (const json* light = f.Get("light")) {
    Fields lf(*light, "light");
    const double az = lf.RequiredNumber("az", -DBL_MAX, DBL_MAX);
    const double el = lf.RequiredNumber("el", -DBL_MAX, DBL_MAX);
    lf.CheckNoOthers();
    t.light = Shortest(az) + "," + Shortest(el);
  }
  if (const json* material = f.Get("material")) {
    Fields mf(*material, "material");
    const Material d;
    const double ka = mf.Number("ka", d.ka, -DBL_MAX, DBL_MAX);
    const double kd = mf.Number("kd", d.kd, -DBL_MAX, DBL_MAX);
    const double ks = mf.Number("ks", d.ks, -DBL_MAX, DBL_MAX);
    const double p = mf.Number("p", d.p, -DBL_MAX, DBL_MAX);
    mf.CheckNoOthers();
    t.material = Shortest(ka) + "," + Shortest(kd) + "," + Shortest(ks) + "," +
                 Shortest(p);
  }
  const std::string go = f.String("gradient_opacity", "");
  ShadeText checked = t;
  if (!go.empty() && go != "none") {
    t.gradient_opacity = go;
    // A table of M,factor rows under the root, or a preset.
    checked.gradient_opacity =
        EndsWithNoCase(go, ".csv")
            ? ResolveUnderRoot(root.string(), go, "gradient_opacity")
            : go;
  }
  auto value_of = [&](const std::string& field) {
    for (const auto& [name, value] : given) {
      if (name == field) return value;
    }
    return std::string();
  };
  try {
    s.request = ParseShadeRequest(checked);
  } catch (const UsageError& e) {
    // Named as the viewer names it, with the JSON value given.
    const std::string message = e.what();
    for (const auto& [option, field] : kFieldOfOption) {
      if (message.rfind(option, 0) != 0) continue;
      const std::string text = field == std::string("light")      ? t.light
                               : field == std::string("material") ? t.material
                               : field == std::string("mode")
                                   ? t.mode
                                   : checked.gradient_opacity;
      // A bad CSV: its line and value, the path relative to the root.
      throw ParamError(field, value_of(field),
                       AsFields(RootRelativeMessage(root, ReasonOf(message, option, text))));
    }
    throw ParamError("shade", "", AsFields(message));
  }
  s.request.gradient_opacity =
      t.gradient_opacity.empty() ? "none" : t.gradient_opacity;
  return s;
}

void CheckShadingEngine(const ShadeFields& s, const EngineChoice& choice) {
  try {
    CheckEngineFits(s.request, choice.engine, choice.core);
  } catch (const UsageError& e) {
    const std::string message = e.what();
    const bool mode = message.rfind("--mode", 0) == 0;
    const std::string field = mode ? "mode" : s.request.shade ? "shade" : "gradient_opacity";
    const std::string value = mode ? RenderModeName(s.request.mode)
                              : s.request.shade ? "true"
                                                : s.text.gradient_opacity;
    const std::string option = mode ? std::string("--mode ") + RenderModeName(s.request.mode)
                               : s.request.shade ? "--shade"
                                                 : "--gradient-opacity";
    throw ParamError(field, value,
                     AsFields(ReasonOf(message, option, s.request.gradient_opacity)));
  }
}

json ShadingInfo() {
  const Material m;
  json modes = json::array();
  for (RenderMode mode :
       {RenderMode::kComposite, RenderMode::kMip, RenderMode::kMinip}) {
    modes.push_back(RenderModeName(mode));
  }
  return {{"modes", modes},
          {"gradient_opacity_presets", GradientOpacityPresets()},
          {"material", {{"ka", m.ka}, {"kd", m.kd}, {"ks", m.ks}, {"p", m.p}}}};
}

json ShadeCliArgs(const ShadeFields& s) {
  const ShadeText& t = s.text;
  json a = json::array();
  if (!t.mode.empty()) a.insert(a.end(), {"--mode", t.mode});
  if (t.shade) a.push_back("--shade");
  if (!t.light.empty()) a.insert(a.end(), {"--light", t.light});
  if (!t.material.empty()) a.insert(a.end(), {"--material", t.material});
  if (t.two_sided) a.push_back("--two-sided");
  if (!t.gradient_opacity.empty())
    a.insert(a.end(), {"--gradient-opacity", t.gradient_opacity});
  return a;
}

}  // namespace vrc::host::serve
