// libvolcast.so is the static libraries of src/ linked whole (package/CMakeLists.txt); a shared
// library target needs a source of its own, and this is it.
namespace volcast {}
