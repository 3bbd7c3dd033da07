// The Python Volume: a volcast::Volume whose voxels are a numpy array's (no copy) or a reader's.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "volcast/io.h"
#include "volcast/volume.h"

namespace volcast::python {

namespace py = pybind11;

struct PyVolume {
  std::shared_ptr<Volume> volume;
  py::object sourceArray;  // the caller's array (None for a loaded volume)
  uint64_t version = 0;    // bumped by every change: renderers then set the volume again
  std::vector<std::string> notes;
};

// Views a C-contiguous 3D u8/u16/i16/f32 array of shape (z, y, x) without copying it; the array
// is kept alive by the volume. Raises ValueError (the library's message shape) for anything else.
PyVolume volumeFromArray(const py::array& array);
// Refuses NaN/Inf voxels of float volumes (a wrapped array is never written to) and caches the
// value range once, so renderers on several threads only read the volume.
void checkVoxels(Volume& volume);
// An owner for Volume::wrap that holds a Python object and drops it under the GIL.
std::shared_ptr<void> keepAlive(py::object object);

py::dtype dtypeOf(VoxelType type);
std::optional<VoxelType> voxelTypeOf(const py::dtype& dtype);
// A voxel type from a string as the CLI's --type takes it (u8, u16, i16, f32) or a numpy dtype.
VoxelType parseDtypeArgument(const py::object& dtype);
void setVector(std::array<float, 3>& field, const std::array<float, 3>& value, const char* name,
               bool positive);
// load()'s options: the format, and for a headerless raw file dims and dtype (both or neither),
// spacing, endian ("little" or "big") and the header bytes to skip. No progress bar.
LoadOptions loadOptionsOf(const std::optional<std::string>& format,
                          const std::optional<std::array<int64_t, 3>>& dims,
                          const py::object& dtype,
                          const std::optional<std::array<float, 3>>& spacing,
                          const std::string& endian, uint64_t headerBytes);

}  // namespace volcast::python
