// __cuda_array_interface__ (version 2 and 3): shape, typestr, data, strides, stream.
#include "cuda_array.h"

#include <cmath>
#include <string>

#include "volcast/cuda_interop.h"
#include "volcast/error.h"
#include "volcast/renderer.h"

namespace volcast::python {

namespace {

const char* kWhat = "device array";

VoxelType deviceVoxelType(const std::string& typestr) {
  // '|' (not applicable) or '<' (little-endian, this machine's and the GPU's order).
  const std::string code = typestr.size() == 3 && typestr[0] != '>' ? typestr.substr(1) : "";
  if (code == "u1") return VoxelType::U8;
  if (code == "u2") return VoxelType::U16;
  if (code == "i2") return VoxelType::I16;
  if (code == "f4") return VoxelType::F32;
  throwBadInput(kWhat, "typestr", "|u1, <u2, <i2 or <f4 (uint8, uint16, int16, float32)", typestr);
}

Dims deviceDims(const py::dict& cai) {
  const auto shape = cai["shape"].cast<std::vector<int64_t>>();
  if (shape.size() != 3) {
    throwBadInput(kWhat, "shape", "3 dimensions (z, y, x)", std::to_string(shape.size()));
  }
  if (shape[0] < 1 || shape[1] < 1 || shape[2] < 1) {
    throwBadInput(kWhat, "shape", "three positive sizes",
                  std::to_string(shape[0]) + ", " + std::to_string(shape[1]) + ", " +
                      std::to_string(shape[2]));
  }
  return Dims{shape[2], shape[1], shape[0]};
}

// strides None means C-contiguous; explicit strides must say the same.
void requireContiguous(const py::dict& cai, const Dims& d, std::size_t voxelBytes) {
  if (!cai.contains("strides") || cai["strides"].is_none()) return;
  const auto s = cai["strides"].cast<std::vector<int64_t>>();
  const int64_t x = int64_t(voxelBytes);
  if (s.size() != 3 || s[2] != x || s[1] != x * d.x || s[0] != x * d.x * d.y) {
    throwBadInput(kWhat, "strides", "C-contiguous voxels, x fastest",
                  "a strided view (cupy.ascontiguousarray makes a contiguous copy)");
  }
}

// The value range decides the TF window; the host cannot read device memory, so the array's
// own reductions give it (CuPy and PyTorch arrays have min() and max(); NaN propagates).
ValueRange deviceRange(const py::object& array) {
  if (!py::hasattr(array, "min") || !py::hasattr(array, "max")) {
    throwBadInput(kWhat, "value range", "an array with min() and max() (CuPy, PyTorch)",
                  py::str(py::type::of(array).attr("__name__")).cast<std::string>());
  }
  const double lo = py::float_(array.attr("min")()), hi = py::float_(array.attr("max")());
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throwBadInput(kWhat, "values", "finite numbers", "NaN/Inf voxels (replace them first)");
  }
  return ValueRange{lo, hi};
}

// Version 3: the producer's stream must be waited for before the voxels are read (0 is not a
// valid value there; None or no entry: nothing to wait for).
void waitForProducer(const py::object& array) {
  const py::dict cai = array.attr("__cuda_array_interface__");
  if (!cai.contains("stream") || cai["stream"].is_none()) return;
  const auto stream = cai["stream"].cast<uintptr_t>();
  if (stream == 0) throwBadInput(kWhat, "stream", "None, 1, 2 or a stream handle", "0");
  py::gil_scoped_release nogil;
  synchronizeCudaStream(stream);
}

}  // namespace

bool hasCudaArrayInterface(const py::object& object) {
  return py::hasattr(object, "__cuda_array_interface__");
}

PyVolume volumeFromCudaArray(const py::object& object) {
  if (!cudaBackendBuilt()) {
    throw Error(ErrorKind::Runtime, std::string(kWhat) +
                                        ": this build of volcast has no CUDA backend (configure "
                                        "with VOLCAST_CUDA=ON); copy the array to the host "
                                        "(e.g. cupy.asnumpy) for the CPU backend");
  }
  if (!cudaDeviceAvailable()) {
    throw Error(ErrorKind::Runtime, std::string(kWhat) + ": no CUDA device is present");
  }
  const py::dict cai = object.attr("__cuda_array_interface__");
  if (cai.contains("mask") && !cai["mask"].is_none()) {
    throwBadInput(kWhat, "mask", "None", "a masked array");
  }
  const VoxelType type = deviceVoxelType(cai["typestr"].cast<std::string>());
  const Dims dims = deviceDims(cai);
  requireContiguous(cai, dims, voxelSize(type));
  const auto data = cai["data"].cast<py::tuple>();
  auto* ptr = reinterpret_cast<std::byte*>(data[0].cast<uintptr_t>());
  waitForProducer(object);
  PyVolume out;
  out.volume = std::make_shared<Volume>(
      Volume::wrapDevice(dims, type, keepAlive(object), ptr, deviceRange(object)));
  out.volume->source = kWhat;
  out.sourceArray = object;
  return out;
}

bool isDeviceVolume(const PyVolume& volume) {
  return volume.volume->memory() == VoxelMemory::CudaDevice;
}

py::object deviceArrayView(const PyVolume& volume) {
  return volume.sourceArray;
}

void refreshDeviceVolume(PyVolume& v) {
  waitForProducer(v.sourceArray);
  const Volume& old = *v.volume;
  auto fresh = std::make_shared<Volume>(
      Volume::wrapDevice(old.dims(), old.type(), keepAlive(v.sourceArray),
                         const_cast<std::byte*>(old.data()), deviceRange(v.sourceArray)));
  fresh->spacing = old.spacing;
  fresh->origin = old.origin;
  fresh->source = old.source;
  v.volume = std::move(fresh);
}

}  // namespace volcast::python
