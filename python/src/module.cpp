// _volcast: the compiled half of the `volcast` package (volcast/__init__.py is the other).
#include "bindings.h"
#include "volcast/io.h"
#include "volcast/renderer.h"

PYBIND11_MODULE(_volcast, m) {
  namespace vp = volcast::python;
  m.doc() = "volcast: direct volume rendering of numpy arrays and volume files (CPU and CUDA).";
  vp::bindErrors(m);
  vp::bindVolume(m);
  vp::bindTransferFunction(m);
  vp::bindCamera(m);
  vp::bindImage(m);
  vp::bindRenderer(m);
  vp::bindDistributed(m);
  m.def("cuda_backend_built", &volcast::cudaBackendBuilt,
        "True when this build has the CUDA backend.");
  m.def("cuda_device_available", &volcast::cudaDeviceAvailable,
        "True when the CUDA backend is built and a CUDA device is present.");
  m.def("exr_available", &volcast::exrAvailable, "True when this build writes OpenEXR (.exr).");
}
