// volcast.Volume (from an array, no copy) and volcast.load (every reader of include/volcast/io.h).
#include <pybind11/stl.h>

#include "bindings.h"
#include "cuda_array.h"
#include "py_volume.h"
#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast::python {

namespace {

using Vec3 = std::array<float, 3>;

py::tuple dimsTuple(const Dims& d) {
  return py::make_tuple(d.x, d.y, d.z);
}

PyVolume makeVolume(const py::object& array, const std::optional<Vec3>& spacing,
                    const std::optional<Vec3>& origin) {
  PyVolume v;
  if (hasCudaArrayInterface(array)) {
    v = volumeFromCudaArray(array);
  } else {
    const py::array a = py::array::ensure(array);  // no copy for arrays and buffers
    if (!a) {
      throwBadInput("array", "type", "a numpy array or an object with the buffer protocol",
                    py::str(py::type::of(array).attr("__name__")).cast<std::string>());
    }
    v = volumeFromArray(a);
  }
  if (spacing) setVector(v.volume->spacing, *spacing, "spacing", true);
  if (origin) setVector(v.volume->origin, *origin, "origin", false);
  return v;
}

RawParams rawParams(const std::array<int64_t, 3>& dims, const py::object& dtype,
                    const std::optional<Vec3>& spacing, const std::string& endian,
                    uint64_t headerBytes) {
  RawParams raw;
  raw.dims = {dims[0], dims[1], dims[2]};  // zero or absurd dims: the reader refuses them
  raw.type = parseDtypeArgument(dtype);
  if (spacing) setVector(raw.spacing, *spacing, "spacing", true);
  if (endian != "little" && endian != "big") throwBadInput("load", "endian", "little|big", endian);
  raw.endian = endian == "big" ? Endian::Big : Endian::Little;
  raw.headerBytes = headerBytes;
  return raw;
}

}  // namespace

LoadOptions loadOptionsOf(const std::optional<std::string>& format,
                          const std::optional<std::array<int64_t, 3>>& dims,
                          const py::object& dtype, const std::optional<Vec3>& spacing,
                          const std::string& endian, uint64_t headerBytes) {
  LoadOptions opt;
  opt.progress = false;
  if (format) opt.format = *format;
  if (dims.has_value() != !dtype.is_none())
    throw Error(ErrorKind::Usage, "raw volumes need both dims=(x, y, z) and dtype=");
  if (dims) opt.raw = rawParams(*dims, dtype, spacing, endian, headerBytes);
  return opt;
}

namespace {

PyVolume load(const std::string& path, const std::optional<std::string>& format,
              const std::optional<std::array<int64_t, 3>>& dims, const py::object& dtype,
              const std::optional<Vec3>& spacing, const std::string& endian, uint64_t headerBytes) {
  LoadOptions opt = loadOptionsOf(format, dims, dtype, spacing, endian, headerBytes);
  PyVolume v;
  opt.notes = &v.notes;
  {
    py::gil_scoped_release nogil;
    v.volume = std::make_shared<Volume>(loadVolume(path, opt));
  }
  // As the CLI does: NaN/Inf voxels of a file are set to the minimum, with a warning.
  if (const uint64_t bad = v.volume->replaceNonFinite()) {
    const std::string msg = v.volume->source + ": " + std::to_string(bad) +
                            " NaN/Inf voxels treated as empty (set to the minimum)";
    PyErr_WarnEx(PyExc_RuntimeWarning, msg.c_str(), 1);
  }
  checkVoxels(*v.volume);
  return v;
}

// Volume::spacing and Volume::origin as properties: tuples out, checked on the way in.
template <Vec3 Volume::*field>
auto vectorGetter() {
  return [](const PyVolume& v) { return tuple3((*v.volume).*field); };
}
template <Vec3 Volume::*field>
auto vectorSetter(const char* name, bool positive) {
  return [name, positive](PyVolume& v, const Vec3& value) {
    setVector((*v.volume).*field, value, name, positive);
    ++v.version;  // renderers set the volume again
  };
}

py::object arrayView(py::object self) {
  auto& v = self.cast<PyVolume&>();
  if (isDeviceVolume(v)) return deviceArrayView(v);
  const Volume& vol = *v.volume;
  const Dims d = vol.dims();
  // The caller's array as the base keeps its flags (read-only stays read-only).
  py::handle base = v.sourceArray.is_none() ? py::handle(self) : py::handle(v.sourceArray);
  return py::array(dtypeOf(vol.type()), std::vector<py::ssize_t>{d.z, d.y, d.x}, {}, vol.data(),
                   base);
}

}  // namespace

void bindVolume(py::module_& m) {
  py::class_<PyVolume>(m, "Volume", R"doc(
A scalar volume: voxels, spacing and origin.

Volume(array, spacing=None, origin=None) views a C-contiguous 3D numpy array (or any buffer) of
dtype uint8, uint16, int16 or float32 with shape (z, y, x) -- x varies fastest -- without copying
it; the volume keeps the array alive. An object with __cuda_array_interface__ (e.g. a CuPy array)
stays on the GPU for the CUDA backend. spacing and origin are (x, y, z) in world units, like the
CLI's --spacing. Float voxels must be finite. After writing into the array, call modified().
)doc")
      .def(py::init(&makeVolume), py::arg("array"), py::arg("spacing") = py::none(),
           py::arg("origin") = py::none())
      .def_property_readonly("array", &arrayView,
                             "The voxels as a numpy array of shape (z, y, x), no copy.")
      .def_property_readonly(
          "dims", [](const PyVolume& v) { return dimsTuple(v.volume->dims()); },
          "Voxels per axis (x, y, z).")
      .def_property_readonly(
          "shape",
          [](const PyVolume& v) {
            const Dims d = v.volume->dims();
            return py::make_tuple(d.z, d.y, d.x);
          },
          "The array's shape (z, y, x).")
      .def_property_readonly(
          "dtype", [](const PyVolume& v) { return dtypeOf(v.volume->type()); }, "numpy dtype.")
      .def_property("spacing", vectorGetter<&Volume::spacing>(),
                    vectorSetter<&Volume::spacing>("spacing", true),
                    "World units per voxel step (x, y, z).")
      .def_property("origin", vectorGetter<&Volume::origin>(),
                    vectorSetter<&Volume::origin>("origin", false),
                    "World position (x, y, z) of voxel (0, 0, 0).")
      .def_property_readonly(
          "value_range",
          [](const PyVolume& v) {
            const ValueRange r = v.volume->valueRange();
            return py::make_tuple(r.min, r.max);
          },
          "(min, max) of the stored values (finite ones).")
      .def_property_readonly(
          "nbytes", [](const PyVolume& v) { return v.volume->byteSize(); }, "Bytes of voxels.")
      .def_property_readonly(
          "data_ptr",
          [](const PyVolume& v) { return reinterpret_cast<uintptr_t>(v.volume->data()); },
          "Address of the first voxel (host, or device for a GPU array).")
      .def_property_readonly(
          "on_device", [](const PyVolume& v) { return isDeviceVolume(v); },
          "True for a volume made from a __cuda_array_interface__ array.")
      .def_property_readonly(
          "source", [](const PyVolume& v) { return v.volume->source; }, "Where it came from.")
      .def_readonly("notes", &PyVolume::notes,
                    "What the reader noted (conversions, reorientation).")
      .def(
          "modified",
          [](PyVolume& v) {
            if (isDeviceVolume(v)) {
              refreshDeviceVolume(v);
            } else {
              v.volume->mutableData();  // drops the cached value range
              checkVoxels(*v.volume);
            }
            ++v.version;
          },
          "Call after writing into the array: renderers rebuild their acceleration data.")
      .def("__repr__", [](const PyVolume& v) {
        const Dims d = v.volume->dims();
        return "<volcast.Volume " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" +
               std::to_string(d.z) + " " + std::string(toString(v.volume->type())) + " from " +
               v.volume->source + ">";
      });

  m.def("load", &load, py::arg("path"), py::arg("format") = py::none(),
        py::arg("dims") = py::none(), py::arg("dtype") = py::none(),
        py::arg("spacing") = py::none(), py::arg("endian") = "little", py::arg("header_bytes") = 0,
        R"doc(
Reads a volume file in any format volcast knows (formats()): NRRD, MetaImage, NIfTI, MGH, DICOM
series (a folder), VTK, VTI, SLC, TIFF, OpenVDB, vtk.js, raw. Headerless raw files need
dims=(x, y, z) and dtype= ("u8", "u16", "i16", "f32" or a numpy dtype), optionally spacing=,
endian= and header_bytes=. NaN/Inf voxels are set to the minimum with a RuntimeWarning, as the
CLI does. Raises ValueError with the reader's message for a bad file.
)doc");
  m.def(
      "formats",
      [] {
        py::dict out;
        for (const FormatSupport& f : volumeFormats())
          out[py::str(f.name)] = f.available;
        return out;
      },
      "The readers of this build: {format name: available}.");
}

}  // namespace volcast::python
