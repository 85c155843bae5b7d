// SPDX-License-Identifier: MIT
// vrc.Volume: a loaded or generated volume, its voxels a numpy view.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "host/core/volume.h"
#include "host/io/generate.h"
#include "host/io/importers.h"
#include "host/io/load_volume.h"
#include "host/python/py_vrc.h"

namespace vrc::python {

namespace {

// What a writable view of the voxels has for its base: the Volume, kept
// alive, and counted among its live views (PyVolume: the kept blocks serve
// no render while one lives; its start and its end each move the
// generation on, so that blocks built before or during its life are not
// taken after it).
struct VoxelKeeper {
  explicit VoxelKeeper(py::object owner)
      : volume(std::move(owner)), v(&volume.cast<PyVolume&>()) {
    ++v->views;
    ++v->generation;
  }
  ~VoxelKeeper() {
    --v->views;
    ++v->generation;
  }
  VoxelKeeper(const VoxelKeeper&) = delete;
  VoxelKeeper& operator=(const VoxelKeeper&) = delete;
  py::object volume;
  PyVolume* v;
};

// The volume's voxels as a (z, y, x) uint16 array over its own memory, its
// base a VoxelKeeper of `owner` (the Python Volume).
py::array VoxelArray(py::object owner) {
  host::Volume& v = owner.cast<PyVolume&>().volume;
  py::object keeper = py::cast(std::make_unique<VoxelKeeper>(owner));
  const auto s = static_cast<py::ssize_t>(sizeof(uint16_t));
  return py::array_t<uint16_t>(
      {static_cast<py::ssize_t>(v.nz()), static_cast<py::ssize_t>(v.ny()),
       static_cast<py::ssize_t>(v.nx())},
      {s * v.nx() * v.ny(), s * v.nx(), s}, v.data(), keeper);
}

std::array<uint32_t, 3> DimsArg(uint32_t size, const py::object& dims) {
  if (dims.is_none()) {
    if (size == 0)
      throw ArgumentError("--size or --dims: one of them is required");
    host::Volume::CheckedVoxelCount(size, size, size,
                                    "--size " + std::to_string(size));
    return {size, size, size};
  }
  if (size != 0)
    throw ArgumentError("--size " + std::to_string(size) + ": not with --dims");
  std::string text;
  if (py::isinstance<py::str>(dims)) {
    text = dims.cast<std::string>();
  } else {
    for (const py::handle d : dims) {
      text += (text.empty() ? "" : ",") + py::str(d).cast<std::string>();
    }
  }
  const auto d = AsArgument([&] { return host::ParseDims(text, "--dims"); });
  return {static_cast<uint32_t>(d[0]), static_cast<uint32_t>(d[1]),
          static_cast<uint32_t>(d[2])};
}

// The options of `vrc generate KIND` a kind takes, by keyword.
void CheckOptions(const std::string& kind, const py::kwargs& options,
                  const std::vector<std::string>& takes) {
  for (const auto& item : options) {
    const std::string name = py::str(item.first).cast<std::string>();
    bool known = false;
    for (const std::string& t : takes) known = known || t == name;
    if (!known) {
      std::string list;
      for (const std::string& t : takes) list += (list.empty() ? "" : ", ") + t;
      throw ArgumentError("generate " + kind + ": no option '" + name +
                          "' (it takes " + (list.empty() ? "none" : list) +
                          ")");
    }
  }
}

template <typename T>
void Take(const py::kwargs& options, const char* name, T* field) {
  if (options.contains(name)) *field = options[name].cast<T>();
}

int64_t NonNegative(const py::kwargs& options, const char* name) {
  const int64_t v = options[name].cast<int64_t>();
  if (v < 0)
    throw ArgumentError(std::string("--") + name + " " + std::to_string(v) +
                        ": must be >= 0");
  return v;
}

double Positive(const py::kwargs& options, const char* name) {
  const double v = options[name].cast<double>();
  if (!(v > 0))
    throw ArgumentError(std::string("--") + name + " " +
                        py::str(options[name]).cast<std::string>() +
                        ": must be positive");
  return v;
}

PyVolume Generate(const std::string& kind, uint32_t size,
                  const py::object& dims, int bits, const py::kwargs& options) {
  const char* kinds = "sphere, onion, marschner-lobb, blobs or new";
  if (kind != "sphere" && kind != "onion" && kind != "marschner-lobb" &&
      kind != "blobs" && kind != "new") {
    throw ArgumentError("generate '" + kind + "': expected " + kinds);
  }
  AsArgument([&] { host::Volume::CheckBits(bits, "voxel_bits"); });
  const std::array<uint32_t, 3> d = DimsArg(size, dims);
  PyVolume out;
  out.name = kind;
  if (kind == "sphere") {
    CheckOptions(kind, options, {"radius", "inside", "outside"});
    host::SphereOptions o;
    o.dims = d;
    o.bits = bits;
    if (options.contains("radius")) o.radius = Positive(options, "radius");
    if (options.contains("inside")) o.inside = NonNegative(options, "inside");
    if (options.contains("outside"))
      o.outside = NonNegative(options, "outside");
    out.volume = AsArgument([&] { return host::GenerateSphere(o); });
  } else if (kind == "onion") {
    CheckOptions(kind, options, {"radius", "shells", "values", "outside"});
    host::OnionOptions o;
    o.dims = d;
    o.bits = bits;
    if (options.contains("radius")) o.radius = Positive(options, "radius");
    Take(options, "shells", &o.shells);
    Take(options, "values", &o.values);
    Take(options, "outside", &o.outside);
    out.volume = AsArgument([&] { return host::GenerateOnion(o); });
  } else if (kind == "marschner-lobb") {
    CheckOptions(kind, options, {"fm", "alpha"});
    host::MarschnerLobbOptions o;
    o.dims = d;
    o.bits = bits;
    Take(options, "fm", &o.fm);
    Take(options, "alpha", &o.alpha);
    out.volume = AsArgument([&] { return host::GenerateMarschnerLobb(o); });
  } else if (kind == "blobs") {
    CheckOptions(kind, options, {"count", "seed", "noise"});
    host::BlobsOptions o;
    o.dims = d;
    o.bits = bits;
    Take(options, "count", &o.count);
    Take(options, "seed", &o.seed);
    Take(options, "noise", &o.noise);
    out.volume = AsArgument([&] { return host::GenerateBlobs(o); });
  } else {
    CheckOptions(kind, options, {});
    out.volume = host::Volume(d[0], d[1], d[2], bits, "--dims");
  }
  return out;
}

// A copy of a (z, y, x) array of whole numbers within the bits. Its shape
// is checked against the volume's limits before anything is converted or
// allocated, and the voxels are copied straight into the volume (no wider
// copy of the array on the way).
PyVolume FromArray(const py::array& a, int bits,
                   const std::array<float, 3>& spacing,
                   const std::string& name) {
  AsArgument([&] { host::Volume::CheckBits(bits, "bits"); });
  AsArgument([&] { host::Volume::CheckSpacing(spacing, "array"); });
  if (a.ndim() != 3) {
    throw ArgumentError("array: " + std::to_string(a.ndim()) +
                        " dimensions; a volume is a 3-D array (z, y, x)");
  }
  const py::dtype kind = a.dtype();
  if (kind.kind() != 'u' && kind.kind() != 'i' && kind.kind() != 'b') {
    throw ArgumentError("array: dtype " +
                        py::str(kind.attr("name")).cast<std::string>() +
                        "; voxels are whole numbers (uint8, uint16, ...)");
  }
  for (int i = 0; i < 3; ++i) {
    if (a.shape(i) < 1 ||
        a.shape(i) > static_cast<py::ssize_t>(host::kMaxDim)) {
      throw ArgumentError(
          "array: shape " + py::str(a.attr("shape")).cast<std::string>() +
          ": each side must be 1 .. " + std::to_string(host::kMaxDim));
    }
  }
  const uint64_t nx = static_cast<uint64_t>(a.shape(2)),
                 ny = static_cast<uint64_t>(a.shape(1)),
                 nz = static_cast<uint64_t>(a.shape(0));
  AsArgument([&] { host::Volume::CheckedVoxelCount(nx, ny, nz, "array"); });
  // The range by numpy's own reductions over the array as it is.
  const py::module_ np = py::module_::import("numpy");
  const int64_t max = (int64_t{1} << bits) - 1;
  const py::object lo = a.attr("min")(), hi = a.attr("max")();
  if (lo < py::int_(0) || hi > py::int_(max)) {
    const py::object bad =
        np.attr("logical_or")(np.attr("less")(a, 0), np.attr("greater")(a, max));
    const uint64_t i = np.attr("flatnonzero")(bad)[py::int_(0)].cast<uint64_t>();
    const py::object value = a.attr("reshape")(-1)[py::int_(i)];
    throw ArgumentError(
        "array: voxel (x " + std::to_string(i % nx) + ", y " +
        std::to_string(i / nx % ny) + ", z " + std::to_string(i / nx / ny) +
        ") value " + py::str(py::int_(value)).cast<std::string>() + ": outside 0 .. " +
        std::to_string(max) + " of " + std::to_string(bits) + " bits");
  }
  PyVolume out;
  out.name = name;
  out.volume = AsArgument([&] {
    return host::Volume(static_cast<uint32_t>(nx), static_cast<uint32_t>(ny),
                        static_cast<uint32_t>(nz), bits, "array");
  });
  // The volume's voxels as an array over its memory (the capsule only keeps
  // numpy from copying; the volume outlives the copy below).
  const auto s2 = static_cast<py::ssize_t>(sizeof(uint16_t));
  py::array_t<uint16_t> into(
      {static_cast<py::ssize_t>(nz), static_cast<py::ssize_t>(ny),
       static_cast<py::ssize_t>(nx)},
      {s2 * static_cast<py::ssize_t>(nx * ny), s2 * static_cast<py::ssize_t>(nx), s2},
      out.volume.data(), py::capsule(out.volume.data(), [](void*) {}));
  np.attr("copyto")(into, a, py::arg("casting") = "unsafe");
  out.volume.spacing = spacing;
  return out;
}

}  // namespace

void RegisterVolume(py::module_& m) {
  py::class_<VoxelKeeper>(m, "VoxelView",
                          "The base of a writable view of a Volume's voxels "
                          "(Volume.array): keeps the Volume alive.")
      .def_readonly("volume", &VoxelKeeper::volume, "the Volume viewed");
  py::class_<PyVolume>(
      m, "Volume", py::buffer_protocol(),
      "A scalar volume: nx x ny x nz voxels of `bits` (8..16), one uint16 "
      "a voxel, x fastest, then y, then z (host/core/volume.h).")
      .def_property_readonly("array", &VoxelArray,
                             "The voxels as a numpy uint16 array of shape (nz, "
                             "ny, nx), index [z, y, x], "
                             "viewing the volume's own memory (no copy; its "
                             "base keeps this Volume alive, as its .volume). "
                             "Writes go into the volume; a render refuses "
                             "values above 2^bits - 1. While the array lives "
                             "renders build the skipping's blocks anew "
                             "(docs/PYTHON.md).")
      // The buffer protocol (np.asarray(volume), memoryview) hands out an
      // array's: a writable view like any other, counted while it lives.
      .def_buffer([](PyVolume& self) {
        py::array a =
            VoxelArray(py::cast(&self, py::return_value_policy::reference));
        auto* view = new Py_buffer();
        if (PyObject_GetBuffer(a.ptr(), view, PyBUF_RECORDS) != 0) {
          delete view;
          throw py::error_already_set();
        }
        return py::buffer_info(view, true);  // released with the consumer's
      })
      .def(
          "modified",
          [](PyVolume& self) { ++self.generation; },
          "modified(): the voxels changed: the next render builds the "
          "min-max blocks it skips with again (VTK's Modified()). Writes "
          "through Volume.array and the buffer protocol need it not (a "
          "render builds them while such a view lives, and after it); a "
          "write by other means (a pointer kept from a view gone, ctypes) "
          "does.")
      .def_property_readonly(
          "blocks_built",
          [](const PyVolume& self) { return self.blocks_built; },
          "how many renders built this volume's min-max blocks: the first "
          "render that skips, then one after each change that may have "
          "written the voxels, and every render while a writable view of "
          "them lives (docs/PYTHON.md, \"Renders of one volume\")")
      .def_property_readonly(
          "dims",
          [](const PyVolume& self) {
            const host::Volume& v = self.volume;
            return py::make_tuple(v.nx(), v.ny(), v.nz());
          },
          "(nx, ny, nz), as vrc info prints them")
      .def_property_readonly(
          "shape",
          [](const PyVolume& self) {
            const host::Volume& v = self.volume;
            return py::make_tuple(v.nz(), v.ny(), v.nx());
          },
          "(nz, ny, nx), the array's shape")
      .def_property_readonly(
          "bits", [](const PyVolume& self) { return self.volume.bits(); },
          "the data resolution 8..16 of the values")
      .def_property_readonly(
          "max_value",
          [](const PyVolume& self) { return self.volume.max_value(); },
          "2^bits - 1, the largest value the bits hold")
      .def_property(
          "spacing",
          [](const PyVolume& self) {
            const std::array<float, 3>& s = self.volume.spacing;
            return py::make_tuple(s[0], s[1], s[2]);
          },
          [](PyVolume& self, const std::array<float, 3>& s) {
            AsArgument([&] { host::Volume::CheckSpacing(s, ""); });
            self.volume.spacing = s;
          },
          "(sx, sy, sz), the voxels' spacing: each positive and finite, as "
          "a .vdt's reader takes it")
      .def_readwrite("name", &PyVolume::name,
                     "the name messages and analyze's JSON use (the file it "
                     "was read from)")
      .def(
          "save",
          [](const PyVolume& self, const py::object& path) {
            const std::string p = PathArg(path);
            self.volume.CheckRange(self.name);
            host::SaveVdt(self.volume, p);
          },
          py::arg("path"),
          "save(path): writes the volume to `path` as .vdt (atomically), as "
          "vrc generate does.")
      .def(
          "stats",
          [](const PyVolume& self) {
            const host::VolumeStats s = host::ComputeStats(self.volume);
            py::dict d;
            d["min"] = s.min;
            d["max"] = s.max;
            d["mean"] = s.mean;
            return d;
          },
          "stats(): {'min', 'max', 'mean'} of the voxel values")
      .def("__repr__", [](const PyVolume& self) {
        const host::Volume& v = self.volume;
        return "<vrc.Volume " + self.name + ": " + std::to_string(v.nx()) +
               " x " + std::to_string(v.ny()) + " x " + std::to_string(v.nz()) +
               ", " + std::to_string(v.bits()) + " bits>";
      });

  m.def(
      "load",
      [](const py::object& path, bool anatomical) {
        PyVolume v;
        v.name = PathArg(path);
        py::gil_scoped_release release;
        v.volume = host::LoadVolume(v.name, anatomical);
        return v;
      },
      py::arg("path"), py::arg("anatomical") = false,
      "load(path, anatomical=False): reads the volume at `path` as `vrc "
      "render` does: a .vdt or any file vrc import reads (NRRD, MetaImage, "
      "NIfTI, Voreen .vvd, Inviwo .dat, a folder or pattern of slices). "
      "`anatomical`=True turns it to RAS+ voxel order (vrc render "
      "--anatomical).");
  m.def("generate",
        [](const std::string& kind, uint32_t size, const py::object& dims,
           const py::object& voxel_bits, const py::object& bits,
           const py::kwargs& options) {
          return Generate(kind, size, dims,
                          VoxelBitsArg(voxel_bits, bits, 16, "generate"), options);
        },
        py::arg("kind"), py::arg("size") = 0, py::arg("dims") = py::none(),
        py::arg("voxel_bits") = py::none(), py::arg("bits") = py::none(),
        "generate(kind, size=0, dims=None, voxel_bits=None, bits=None, "
        "**options): the volumes of `vrc generate KIND` (`kind` sphere, "
        "onion, marschner-lobb, blobs) and `vrc new` (kind 'new', all zero): "
        "`size`=N for N^3 or `dims`=(X, Y, Z), `voxel_bits` (default 16; "
        "`bits` is its deprecated spelling), and the kind's own options by "
        "keyword: sphere radius, inside, outside; onion radius, shells, "
        "values, outside; marschner-lobb fm, alpha; blobs count, seed, "
        "noise.");
  m.def("from_array",
        [](const py::array& a, const py::object& voxel_bits,
           const std::array<float, 3>& spacing, const std::string& name,
           const py::object& bits) {
          return FromArray(a, VoxelBitsArg(voxel_bits, bits, 16, "from_array"),
                           spacing, name);
        },
        py::arg("array"), py::arg("voxel_bits") = py::none(),
        py::arg("spacing") = std::array<float, 3>{1.f, 1.f, 1.f},
        py::arg("name") = std::string("array"), py::arg("bits") = py::none(),
        "from_array(array, voxel_bits=None, spacing=(1, 1, 1), name='array', "
        "bits=None): a Volume holding a copy of `array`, (z, y, x) whole "
        "numbers each within 0 .. 2^`voxel_bits` - 1 (default 16; `bits` is "
        "its deprecated spelling), with the voxels' `spacing` (sx, sy, sz) "
        "and the `name` messages use.");
}

}  // namespace vrc::python
