// SPDX-License-Identifier: MIT
// The Python module `vrc`: volumes as numpy arrays (no copy), map tables,
// renders by every engine of the registry with their raw accumulators, and
// the error analysis, through the calls the `vrc` command makes.
#include <dlfcn.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "host/core/option_range.h"
#include "host/engines/registry.h"
#include "host/io/image_io.h"
#include "host/python/py_vrc.h"

namespace vrc::python {

namespace {

// The OpenImageIO module (TIFF slices, image files) lies at
// VRC_PY_IMAGE_MODULE_RELDIR from the installed module's folder; the build
// tree's is found at the path the build baked into host/io.
void AddImageModuleNearModule() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&AddImageModuleNearModule), &info) == 0 ||
      info.dli_fname == nullptr) {
    return;
  }
  const std::filesystem::path dir =
      std::filesystem::path(info.dli_fname).parent_path();
  host::AddImageModuleCandidate(
      (dir / VRC_PY_IMAGE_MODULE_RELDIR / "libvrc_image_oiio.so")
          .lexically_normal()
          .string());
}

}  // namespace

std::string PathArg(const py::handle& path) {
  const py::object s = py::module_::import("os").attr("fspath")(path);
  if (!py::isinstance<py::str>(s)) {
    throw ArgumentError("path " + py::repr(path).cast<std::string>() +
                        ": expected str");
  }
  return s.cast<std::string>();
}

long long OptionInt(const py::handle& value, const std::string& name) {
  const std::string shown = py::str(value).cast<std::string>();
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value)) {
    throw ArgumentError(name + ": value '" + shown + "': expected a whole number");
  }
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0) throw ArgumentError(name + ": value '" + shown + "': out of range");
  AsArgument([&] { host::CheckOptionRange(name, v); });
  return v;
}

namespace {

// A string as json.loads of nlohmann's dump reads it: bytes that are not
// UTF-8 become U+FFFD (dump's error_handler_t::replace).
py::str Utf8Replaced(const std::string& s) {
  PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace");
  if (o == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(o);
}

}  // namespace

// Built directly (dump and json.loads took some 90 us of a 4 ms render,
// with the statistics of every render): the same objects, NaN and the
// infinities as None as dump writes them (null).
py::object ToPython(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::boolean:
      return py::bool_(j.get<bool>());
    case T::number_integer:
      return py::int_(j.get<int64_t>());
    case T::number_unsigned:
      return py::int_(j.get<uint64_t>());
    case T::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case T::string:
      return Utf8Replaced(j.get_ref<const std::string&>());
    case T::array: {
      py::list l(j.size());
      size_t i = 0;
      for (const auto& x : j) l[i++] = ToPython(x);
      return std::move(l);
    }
    case T::object: {
      py::dict d;
      for (const auto& [k, x] : j.items()) d[Utf8Replaced(k)] = ToPython(x);
      return std::move(d);
    }
    default:  // null, and binary or discarded (never in vrc's JSON)
      return py::none();
  }
}

}  // namespace vrc::python

PYBIND11_MODULE(vrc, m) {
  namespace py = pybind11;
  using vrc::python::ArgumentError;
  m.doc() =
      "vrc, the volume ray-caster coprocessor, from Python: load or generate a "
      "volume (Volume.array is a numpy view of its voxels), make a map table, "
      "render it with any engine (software, rtl, systemc, quality maximum) and "
      "get the raw accumulators as numpy, or run the error analysis.";
  m.attr("__version__") = VRC_PY_VERSION;
  vrc::python::AddImageModuleNearModule();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ArgumentError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const vrc::host::UsageError& e) {  // RequestError too
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const vrc::host::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  m.def("image_module", &vrc::host::ImageModulePath,
        "The OpenImageIO module's path (TIFF, EXR, image slices), as `vrc "
        "version` says it.");
  vrc::python::RegisterVolume(m);
  vrc::python::RegisterMap(m);
  vrc::python::RegisterRender(m);
}
