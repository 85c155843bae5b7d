// SPDX-License-Identifier: MIT
// What the Python module's files share: the objects Python holds (a volume
// with its name, a map table with where it came from) and the conversions of
// arguments. Errors keep the `vrc` command's one-line messages: a bad option
// raises ValueError, anything else vrc refuses (a bad file) RuntimeError.
#ifndef VRC_HOST_PYTHON_PY_VRC_H_
#define VRC_HOST_PYTHON_PY_VRC_H_

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "host/core/auto_map.h"
#include "host/core/empty_space.h"
#include "host/core/value_mapping.h"
#include "host/core/error.h"
#include "host/core/map_table.h"
#include "host/core/shade_options.h"
#include "host/core/volume.h"

namespace vrc::python {

namespace py = pybind11;

// A bad argument (the value of an option as the command line would name it):
// raised as ValueError.
class ArgumentError : public host::Error {
 public:
  using host::Error::Error;
};

// Runs `f`, turning a host::Error it throws into an ArgumentError: for the
// parsing of options, before any file is read.
template <typename F>
auto AsArgument(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ArgumentError&) {
    throw;
  } catch (const host::Error& e) {
    throw ArgumentError(e.what());
  }
}

// A volume as Python holds it: the voxels and the name messages and JSON use
// for it (the file it was read from, or what generated it), and the min-max
// blocks its renders skip with, kept from one render to the next while
// nothing can have written the voxels (as VTK keeps what it derives from an
// image until the image's Modified()): the kept blocks serve a render only
// while no writable view of the voxels lives (Volume.array, the buffer
// protocol) and `generation` is still the one they were built at. Making a
// view, its end and Volume.modified() each move `generation` on, so that a
// write through any view, at any time, is seen by the next render.
struct PyVolume {
  host::Volume volume;
  std::string name;
  std::shared_ptr<const host::MinMaxBlocks> blocks;  // null: none kept
  uint64_t blocks_generation = 0;  // `generation` when they were built
  uint64_t generation = 0;
  uint32_t views = 0;         // writable views of the voxels alive
  uint64_t blocks_built = 0;  // renders that built blocks (Volume.blocks_built)
  // The blocks kept, when they still describe the voxels; else null.
  std::shared_ptr<const host::MinMaxBlocks> KeptBlocks() const {
    return blocks && views == 0 && blocks_generation == generation &&
                   blocks->Fits(volume)
               ? blocks
               : nullptr;
  }
};

// A map table and where it came from, as `vrc render --json` reports it:
// "auto" with its window, or the file (or preset) it is.
struct PyMap {
  host::MapTable map;
  bool automatic = false;
  host::Window window;  // fitted to a volume's values (auto, preset from one)
  bool windowed = false;
  host::ValueMapping values;  // that volume's file values of stored ones
  std::string source;  // a file's path, "preset NAME", "csv FILE"
};

// `vrc render`'s map without --map: gray over the automatic window.
PyMap AutoPyMap(const PyVolume& v);
// {"map": ..., "window": [LO, HI] or null, "window_method": ...} into `j`.
void AddMapJson(const PyMap& m, nlohmann::json& j);

// A path argument: str or any os.PathLike (pathlib.Path).
std::string PathArg(const py::handle& path);
// A whole-number option (threads, max_pixels) checked as the command line
// checks `name` ("--threads": host/core/option_range.h), with its message.
long long OptionInt(const py::handle& value, const std::string& name);
// A JSON value as the Python object json.loads makes of it.
py::object ToPython(const nlohmann::json& j);

// shade= (True, False, None, or a dict / object of light, material,
// two_sided, gradient_opacity), gradient_opacity= (a preset, a .csv file or
// 256 factors) and mode=, checked as `vrc render` checks --shade, --light,
// --material, --two-sided, --gradient-opacity and --mode.
host::ShadeRequest ShadeArgs(const py::object& shade, const py::object& gradient_opacity,
                             const std::string& mode, double ert_threshold);

void RegisterVolume(py::module_& m);
void RegisterMap(py::module_& m);
void RegisterRender(py::module_& m);

// The voxel resolution a call asks for: voxel_bits=, or bits= (its
// deprecated spelling there, with a DeprecationWarning), else `fallback`.
inline int VoxelBitsArg(const py::object& voxel_bits, const py::object& bits,
                        int fallback, const std::string& function) {
  if (!bits.is_none()) {
    if (!voxel_bits.is_none()) {
      throw ArgumentError(function + ": voxel_bits or bits (its deprecated "
                          "spelling), not both");
    }
    if (PyErr_WarnEx(PyExc_DeprecationWarning,
                     (function + ": bits= is deprecated; use voxel_bits=").c_str(),
                     1) != 0) {
      throw py::error_already_set();
    }
    return bits.cast<int>();
  }
  return voxel_bits.is_none() ? fallback : voxel_bits.cast<int>();
}

}  // namespace vrc::python

#endif  // VRC_HOST_PYTHON_PY_VRC_H_
