// numpy (or any buffer) -> Volume without a copy, with the checks a file reader would make.
#include <cmath>
#include <string>

#include "py_volume.h"
#include "volcast/error.h"

namespace volcast::python {

namespace {

const char* kWhat = "array";

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

uint64_t countNonFinite(const Volume& v) {
  const float* p = v.as<float>();
  uint64_t bad = 0;
  for (uint64_t i = 0, n = v.voxelCount(); i < n; ++i)
    bad += std::isfinite(p[i]) ? 0 : 1;
  return bad;
}

}  // namespace

std::shared_ptr<void> keepAlive(py::object object) {
  return std::shared_ptr<void>(new py::object(std::move(object)), [](void* p) {
    if (!Py_IsInitialized()) return;  // interpreter gone: nothing left to release
    py::gil_scoped_acquire gil;       // the last owner may be a renderer on another thread
    delete static_cast<py::object*>(p);
  });
}

void checkVoxels(Volume& volume) {
  py::gil_scoped_release nogil;  // a pass over every voxel
  if (volume.type() == VoxelType::F32) {
    if (const uint64_t bad = countNonFinite(volume)) {
      throwBadInput(volume.source, "values", "finite numbers",
                    std::to_string(bad) + " NaN/Inf voxels (replace them, e.g. numpy.nan_to_num)");
    }
  }
  volume.valueRange();
}

PyVolume volumeFromArray(const py::array& a) {
  const auto type = voxelTypeOf(a.dtype());
  if (!type) {
    throwBadInput(kWhat, "dtype", "uint8, uint16, int16 or float32 (native byte order)",
                  py::str(a.dtype()).cast<std::string>());
  }
  if (a.ndim() != 3) throwBadInput(kWhat, "shape", "3 dimensions (z, y, x)", shapeText(a));
  if (a.size() == 0) throwBadInput(kWhat, "shape", "three positive sizes", shapeText(a));
  constexpr py::ssize_t kMaxSide = py::ssize_t(1) << 31;  // the renderers' index arithmetic
  if (a.shape(0) >= kMaxSide || a.shape(1) >= kMaxSide || a.shape(2) >= kMaxSide)
    throwBadInput(kWhat, "shape", "each size below 2^31", shapeText(a));
  if (!(a.flags() & py::array::c_style)) {
    throwBadInput(kWhat, "layout", "C-contiguous voxels, x fastest",
                  "a strided view (numpy.ascontiguousarray makes a contiguous copy)");
  }
  constexpr int kAligned = 0x0100;  // NPY_ARRAY_ALIGNED: the voxels are read as typed values
  if (!(a.flags() & kAligned)) {
    throwBadInput(kWhat, "layout", "voxels aligned to their size", "an unaligned buffer");
  }
  // volcast never writes through the pointer of a wrapped array (read-only arrays are fine).
  auto* data = static_cast<std::byte*>(const_cast<void*>(a.data()));
  PyVolume out;
  out.volume = std::make_shared<Volume>(
      Volume::wrap(Dims{a.shape(2), a.shape(1), a.shape(0)}, *type, keepAlive(a), data));
  out.volume->source = kWhat;
  out.sourceArray = a;
  checkVoxels(*out.volume);
  return out;
}

py::dtype dtypeOf(VoxelType type) {
  switch (type) {
    case VoxelType::U8:
      return py::dtype::of<uint8_t>();
    case VoxelType::U16:
      return py::dtype::of<uint16_t>();
    case VoxelType::I16:
      return py::dtype::of<int16_t>();
    case VoxelType::F32:
      return py::dtype::of<float>();
  }
  return py::dtype::of<uint8_t>();
}

std::optional<VoxelType> voxelTypeOf(const py::dtype& dtype) {
  for (VoxelType t : {VoxelType::U8, VoxelType::U16, VoxelType::I16, VoxelType::F32}) {
    if (dtype.equal(dtypeOf(t)) && dtype.attr("isnative").cast<bool>()) return t;
  }
  return std::nullopt;
}

VoxelType parseDtypeArgument(const py::object& dtype) {
  std::string name;
  if (py::isinstance<py::str>(dtype)) {
    name = dtype.cast<std::string>();  // volcast's names first: "u8" is uint8 here, not numpy's
  } else {
    name = py::str(py::dtype::from_args(dtype).attr("name")).cast<std::string>();
  }
  const auto t = parseVoxelType(name);
  if (!t) throwBadInput("load", "dtype", "u8|u16|i16|f32 (or uint8, uint16, int16, float32)", name);
  return *t;
}

void setVector(std::array<float, 3>& field, const std::array<float, 3>& value, const char* name,
               bool positive) {
  for (float c : value) {
    if (!std::isfinite(c) || (positive && !(c > 0))) {
      throwBadInput(kWhat, name, positive ? "three positive numbers" : "three finite numbers",
                    std::to_string(value[0]) + ", " + std::to_string(value[1]) + ", " +
                        std::to_string(value[2]));
    }
  }
  field = value;
}

}  // namespace volcast::python
