// One catch at the edge: volcast::Error becomes ValueError (usage, bad input) or RuntimeError
// (runtime and GPU failures), with the library's message; std::bad_alloc is pybind11's
// MemoryError.
#include "bindings.h"
#include "volcast/error.h"

namespace volcast::python {

void bindErrors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyObject* type = e.kind() == ErrorKind::Runtime ? PyExc_RuntimeError : PyExc_ValueError;
      PyErr_SetString(type, e.what());
    }
  });
}

}  // namespace volcast::python
