// volcast.Camera: orbit about a volume (the CLI's --camera AZ,EL,DIST), look-at, orthographic.
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.h"
#include "py_distributed.h"
#include "volcast/camera.h"
#include "volcast/error.h"

namespace volcast::python {

namespace {

using Vec3 = std::array<float, 3>;

void requireFov(float fov) {
  if (!(fov > 0.0f && fov < 180.0f))
    throwBadInput("camera", "fov", "in (0, 180) degrees", std::to_string(fov));
}

Projection projectionOf(bool orthographic) {
  return orthographic ? Projection::Orthographic : Projection::Perspective;
}

Camera orbit(const py::object& volume, float azimuth, float elevation, float distance,
             bool orthographic, float fov) {
  if (!(distance > 0.0f) || !std::isfinite(distance))
    throwBadInput("camera", "distance", "a positive number", std::to_string(distance));
  requireFov(fov);
  return Camera::orbit(framedVolume(volume), azimuth, elevation, distance,
                       projectionOf(orthographic), fov);
}

Camera lookAt(const Vec3& eye, const Vec3& target, const Vec3& up, float fov, bool orthographic,
              float orthoHeight) {
  requireFov(fov);
  const float d[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
  if (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 0.0f))
    throwBadInput("camera", "target", "a point other than the eye", "the eye itself");
  if (!(orthoHeight > 0.0f))
    throwBadInput("camera", "ortho_height", "a positive number", std::to_string(orthoHeight));
  Camera c = Camera::lookAt(eye, target, up, fov);
  c.projection = projectionOf(orthographic);
  c.orthoHeight = orthoHeight;
  return c;
}

}  // namespace

void bindCamera(py::module_& m) {
  py::class_<Camera>(m, "Camera", R"doc(
A perspective or orthographic camera in world space (z up by default).

Camera.orbit(volume, azimuth, elevation, distance=1): about the centre of a Volume or a
DistributedVolume (the whole one), as the CLI's --camera AZ,EL,DIST (distance 1 frames its
bounding sphere). Camera.look_at(eye, target, up).
)doc")
      .def(py::init<>())
      .def_static("orbit", &orbit, py::arg("volume"), py::arg("azimuth") = 30.0f,
                  py::arg("elevation") = 20.0f, py::arg("distance") = 1.0f,
                  py::arg("orthographic") = false, py::arg("fov") = 30.0f,
                  "Orbit about the volume's centre; angles in degrees.")
      .def_static("look_at", &lookAt, py::arg("eye"), py::arg("target"),
                  py::arg("up") = Vec3{0, 0, 1}, py::arg("fov") = 30.0f,
                  py::arg("orthographic") = false, py::arg("ortho_height") = 2.0f,
                  "From eye towards target; ortho_height is the view's world height.")
      .def_property(
          "eye", [](const Camera& c) { return tuple3(c.eye); },
          [](Camera& c, const Vec3& v) { c.eye = v; })
      .def_property(
          "target", [](const Camera& c) { return tuple3(c.target); },
          [](Camera& c, const Vec3& v) { c.target = v; })
      .def_property(
          "up", [](const Camera& c) { return tuple3(c.up); },
          [](Camera& c, const Vec3& v) { c.up = v; })
      .def_readwrite("fov", &Camera::fovYDegrees, "Vertical field of view in degrees.")
      .def_readwrite("ortho_height", &Camera::orthoHeight)
      .def_property(
          "orthographic", [](const Camera& c) { return c.projection == Projection::Orthographic; },
          [](Camera& c, bool ortho) { c.projection = projectionOf(ortho); })
      .def("__repr__", [](const Camera& c) {
        auto v = [](const Vec3& a) {
          return "(" + std::to_string(a[0]) + ", " + std::to_string(a[1]) + ", " +
                 std::to_string(a[2]) + ")";
        };
        return std::string("<volcast.Camera ") +
               (c.projection == Projection::Orthographic ? "orthographic" : "perspective") +
               " eye=" + v(c.eye) + " target=" + v(c.target) + ">";
      });
}

}  // namespace volcast::python
