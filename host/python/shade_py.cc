// SPDX-License-Identifier: MIT
// vrc.render's shade=, gradient_opacity= and mode= (docs/DATAPATH.md
// "Shading"): turned into the options `vrc render` takes and checked by the
// same code (host/core/shade_options.h), so that both refuse the same
// values with the same message.
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "host/core/shade_options.h"
#include "host/core/strings.h"
#include "host/python/py_vrc.h"

namespace vrc::python {

namespace {

// A value given as a string or as a sequence of numbers, as the command
// line spells it ("30,20").
std::string Text(const py::handle& value, const std::string& option) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (!py::isinstance<py::sequence>(value)) {
    throw ArgumentError(option + ": expected a string or a sequence of numbers, not " +
                        py::repr(value).cast<std::string>());
  }
  std::string text;
  for (const py::handle x : value) {
    if (!py::isinstance<py::int_>(x) && !py::isinstance<py::float_>(x) &&
        !py::hasattr(x, "__float__")) {
      throw ArgumentError(option + ": " + py::repr(value).cast<std::string>() +
                          ": expected numbers");
    }
    // As Python prints it (0.2, not 0.20000000000000001): the command's text.
    text += (text.empty() ? "" : ",") + py::str(x).cast<std::string>();
  }
  return text;
}

// gradient_opacity=: a preset's name, a CSV file (str or os.PathLike), or
// 256 factors 0 .. 1 (a list or a numpy array), one a magnitude index.
struct GradientOpacityArg {
  std::string text;           // a preset or a file
  std::vector<uint8_t> table;  // from factors
  bool factors = false;
};

GradientOpacityArg GradientOpacityOf(const py::handle& value) {
  GradientOpacityArg g;
  if (value.is_none()) return g;
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    g.text = PathArg(value);
    if (g.text.empty()) throw ArgumentError("--gradient-opacity '': expected a preset or a .csv file");
    return g;
  }
  if (!py::isinstance<py::sequence>(value) && !py::hasattr(value, "__array__")) {
    throw ArgumentError("--gradient-opacity " + py::repr(value).cast<std::string>() +
                        ": expected a preset, a .csv file or 256 factors 0 .. 1");
  }
  std::vector<double> f;
  for (const py::handle x : py::iter(value)) f.push_back(x.cast<double>());
  if (f.size() != host::kMagEntries) {
    throw ArgumentError("--gradient-opacity: " + std::to_string(f.size()) +
                        " factors: expected 256, one a magnitude index 0 .. 255");
  }
  g.factors = true;
  g.table.resize(host::kMagEntries);
  for (size_t m = 0; m < f.size(); ++m) {
    if (!(f[m] >= 0 && f[m] <= 1)) {
      throw ArgumentError("--gradient-opacity: factor " + host::Num(f[m], 6) + " of M " +
                          std::to_string(m) + ": must be in 0 .. 1");
    }
    g.table[m] = static_cast<uint8_t>(std::floor(128 * f[m] + 0.5));
  }
  return g;
}

// The field `key` of shade= (a dict's item, or an object's attribute);
// None when missing.
py::object Field(const py::handle& shade, const char* key) {
  if (py::isinstance<py::dict>(shade)) {
    py::dict d = py::reinterpret_borrow<py::dict>(shade);
    return d.contains(key) ? py::reinterpret_borrow<py::object>(d[key]) : py::none();
  }
  return py::getattr(shade, key, py::none());
}

}  // namespace

host::ShadeRequest ShadeArgs(const py::object& shade, const py::object& gradient_opacity,
                             const std::string& mode, double ert_threshold) {
  host::ShadeText t;
  t.mode = mode;
  t.ert_threshold = ert_threshold;
  py::object go = gradient_opacity;
  if (py::isinstance<py::bool_>(shade)) {
    t.shade = shade.cast<bool>();
  } else if (!shade.is_none()) {
    static const char* kKeys[] = {"light", "material", "two_sided", "gradient_opacity"};
    if (py::isinstance<py::dict>(shade)) {
      for (const auto& item : py::reinterpret_borrow<py::dict>(shade)) {
        const std::string k = py::str(item.first).cast<std::string>();
        bool known = false;
        for (const char* key : kKeys) known = known || k == key;
        if (!known) {
          throw ArgumentError("shade: unknown key '" + k +
                              "' (light, material, two_sided, gradient_opacity)");
        }
      }
    }
    t.shade = true;
    const py::object light = Field(shade, "light");
    if (!light.is_none()) t.light = Text(light, "--light");
    const py::object material = Field(shade, "material");
    if (!material.is_none()) t.material = Text(material, "--material");
    const py::object two = Field(shade, "two_sided");
    if (!two.is_none()) t.two_sided = py::bool_(two).cast<bool>();
    const py::object g = Field(shade, "gradient_opacity");
    if (!g.is_none()) {
      if (!go.is_none()) {
        throw ArgumentError("gradient_opacity: given twice (in shade= and as gradient_opacity=)");
      }
      go = g;
    }
  }
  const GradientOpacityArg g = GradientOpacityOf(go);
  if (!g.factors) t.gradient_opacity = g.text;
  host::ShadeRequest r = host::ParseShadeRequest(t);
  if (g.factors) {
    if (r.mode != host::RenderMode::kComposite) {
      throw ArgumentError(std::string("--gradient-opacity: not with --mode ") +
                          host::RenderModeName(r.mode));
    }
    r.fg = g.table;
    r.gradient_opacity = "table";
  }
  return r;
}

}  // namespace vrc::python
