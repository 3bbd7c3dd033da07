// Device arrays through __cuda_array_interface__ (CuPy, PyTorch, Numba): wrapped where they are,
// for the CUDA backend to copy device to device into its 3D texture.
#pragma once

#include "py_volume.h"

namespace volcast::python {

bool hasCudaArrayInterface(const py::object& object);
// Raises RuntimeError when this build has no CUDA backend or no device is present, ValueError for
// an array the renderer cannot take (dtype, shape, strides, non-finite values).
PyVolume volumeFromCudaArray(const py::object& object);
bool isDeviceVolume(const PyVolume& volume);
// Volume.array of a device volume: the caller's device array itself.
py::object deviceArrayView(const PyVolume& volume);
// After the caller wrote into the device array: the value range again.
void refreshDeviceVolume(PyVolume& volume);

}  // namespace volcast::python
