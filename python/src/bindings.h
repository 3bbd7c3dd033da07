// The parts of the _volcast module, one file each; module.cpp calls them in order.
#pragma once

#include <pybind11/pybind11.h>

#include <array>
#include <mutex>

namespace volcast::python {

namespace py = pybind11;

// (x, y, z) as a Python tuple (pybind11 turns std::array into a list).
inline py::tuple tuple3(const std::array<float, 3>& v) {
  return py::make_tuple(v[0], v[1], v[2]);
}

// f() with the GIL released and m held: one renderer called from several Python threads.
template <class F>
auto lockedWithoutGil(std::mutex& m, F&& f) {
  py::gil_scoped_release nogil;  // before the lock: a waiting thread never holds the GIL
  std::lock_guard<std::mutex> lock(m);
  return f();
}

void bindErrors(py::module_& m);
void bindVolume(py::module_& m);
void bindTransferFunction(py::module_& m);
void bindCamera(py::module_& m);
void bindImage(py::module_& m);
void bindRenderer(py::module_& m);
void bindDistributed(py::module_& m);

}  // namespace volcast::python
