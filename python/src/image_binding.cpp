// volcast.Image: numpy views of a rendered frame, PNG bytes for Jupyter, files, reading back.
#include <pybind11/numpy.h>

#include "bindings.h"
#include "py_image.h"
#include "volcast/io.h"

namespace volcast::python {

namespace {

py::array arrayOf(py::object self) {
  auto& im = self.cast<PyImage&>();
  const py::ssize_t h = im.linear.height(), w = im.linear.width();
  if (im.asUint8) {
    return py::array(py::dtype::of<uint8_t>(), std::vector<py::ssize_t>{h, w, 4}, {},
                     im.srgb8.data(), self);
  }
  return py::array(py::dtype::of<float>(), std::vector<py::ssize_t>{h, w, 4}, {}, im.linear.data(),
                   self);
}

py::bytes png(const PyImage& im, int bits) {
  std::vector<unsigned char> bytes;
  {
    py::gil_scoped_release nogil;
    bytes = encodePng(im.linear, bits);
  }
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

PyImage readImage(const std::string& path) {
  PyImage im;
  const bool exr = path.size() >= 4 && path.compare(path.size() - 4, 4, ".exr") == 0;
  py::gil_scoped_release nogil;
  im.linear = exr ? readExr(path) : readPng(path);
  return im;
}

}  // namespace

void bindImage(py::module_& m) {
  py::class_<PyImage>(m, "Image", R"doc(
A rendered frame. array: numpy (height, width, 4) -- float32 linear premultiplied RGBA, or uint8
sRGB with straight alpha (what an 8-bit PNG stores) when rendered with dtype="uint8"; row 0 is the
top. stats: the render's statistics. Shown as a PNG in Jupyter.
)doc")
      .def_property_readonly("array", &arrayOf, "The pixels as numpy (height, width, 4), no copy.")
      .def(
          "__array__",
          [](py::object self, py::object dtype, py::object copy) {
            py::object a = arrayOf(self);
            if (!dtype.is_none()) a = a.attr("astype")(dtype);
            if (!copy.is_none() && copy.cast<bool>()) a = a.attr("copy")();
            return a;
          },
          py::arg("dtype") = py::none(), py::arg("copy") = py::none())
      .def_readonly("stats", &PyImage::stats, "Render statistics (times in ms, samples, ...).")
      .def_property_readonly("width", [](const PyImage& im) { return im.linear.width(); })
      .def_property_readonly("height", [](const PyImage& im) { return im.linear.height(); })
      .def_property_readonly("shape",
                             [](const PyImage& im) {
                               return py::make_tuple(im.linear.height(), im.linear.width(), 4);
                             })
      .def("png", &png, py::arg("bits") = 8, "PNG file bytes: 8-bit sRGB or 16-bit linear.")
      .def("_repr_png_", [](const PyImage& im) { return png(im, 8); })
      .def(
          "save",
          [](const PyImage& im, const std::string& path, int bits) {
            py::gil_scoped_release nogil;
            writeImage(path, im.linear, bits);
          },
          py::arg("path"), py::arg("bits") = 8,
          "Writes .png (8-bit sRGB or 16-bit linear) or .exr (float, half with bits=16), as the "
          "CLI's -o and --bits.")
      .def("__repr__", [](const PyImage& im) {
        return "<volcast.Image " + std::to_string(im.linear.width()) + "x" +
               std::to_string(im.linear.height()) + (im.asUint8 ? " uint8 sRGB>" : " float32>");
      });
  m.def("read_image", &readImage, py::arg("path"),
        "Reads a PNG (to linear float) or an OpenEXR file (as stored) into an Image.");
}

}  // namespace volcast::python
