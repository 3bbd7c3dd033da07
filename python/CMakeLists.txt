# The Python module `volcast` (pybind11 over include/volcast only). VOLCAST_PYTHON: AUTO builds it
# when Python 3 (with NumPy) and pybind11 are found and says why not otherwise; ON requires them.
# The package is assembled in build/<preset>/python/volcast (PYTHONPATH=build/<preset>/python).
if(VOLCAST_PYTHON STREQUAL "OFF")
  message(STATUS "volcast: Python module OFF (VOLCAST_PYTHON=OFF)")
  return()
endif()
if(VOLCAST_SANITIZE)  # an ASan module cannot load into an uninstrumented interpreter
  message(STATUS "volcast: Python module OFF (sanitizer build)")
  return()
endif()

# Debian's interpreter has NumPy and pybind11; another python3 first on PATH (pyenv) may not.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the volcast module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(_py_missing "")
if(Python3_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _no_numpy
                  OUTPUT_QUIET ERROR_QUIET)
  if(_no_numpy)
    list(APPEND _py_missing "NumPy for ${Python3_EXECUTABLE} (Debian: python3-numpy)")
  endif()
  find_package(pybind11 2.6 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    list(APPEND _py_missing "pybind11 (Debian: pybind11-dev)")
  endif()
else()
  list(APPEND _py_missing "Python 3 headers (Debian: python3-dev)")
endif()
if(_py_missing)
  list(JOIN _py_missing ", " _py_missing_text)
  if(VOLCAST_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "volcast: VOLCAST_PYTHON=ON but missing ${_py_missing_text}")
  endif()
  message(STATUS "volcast: Python module OFF (missing ${_py_missing_text})")
  return()
endif()
message(STATUS "volcast: Python module ON (${Python3_EXECUTABLE}, Python ${Python3_VERSION}, "
               "pybind11 ${pybind11_VERSION})")

set(VOLCAST_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/volcast)
file(GLOB _py_sources CONFIGURE_DEPENDS src/*.cpp)
# NO_EXTRAS: no LTO or stripping (the renderer's code comes from the static libraries as built
# for the CLI, so both compute the same image); hidden visibility set below.
pybind11_add_module(volcast_python MODULE NO_EXTRAS ${_py_sources})
set_target_properties(volcast_python PROPERTIES
  OUTPUT_NAME _volcast CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${VOLCAST_PYTHON_PACKAGE_DIR})
# volcast_dist: MpiSession and DistributedRenderer (with MPI and IceT when the build has them).
target_link_libraries(volcast_python PRIVATE volcast::volcast volcast_dist volcast_warnings)

# The pure-Python part and the stubs, copied next to the module whenever they change.
file(GLOB _py_files CONFIGURE_DEPENDS volcast/*.py volcast/*.pyi volcast/py.typed)
set(_py_copied "")
foreach(f ${_py_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${VOLCAST_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${VOLCAST_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${f} VERBATIM)
  list(APPEND _py_copied ${VOLCAST_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(volcast_python_files ALL DEPENDS ${_py_copied})
add_dependencies(volcast_python volcast_python_files)

# pytest as one ctest entry (label python): the module from the build tree, the CLI beside it.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _no_pytest
                OUTPUT_QUIET ERROR_QUIET)
if(VOLCAST_BUILD_TESTS AND _no_pytest)
  message(STATUS "volcast: Python tests OFF (no pytest for ${Python3_EXECUTABLE}; Debian: "
                 "python3-pytest)")
elseif(VOLCAST_BUILD_TESTS)
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VOLCAST_CLI=$<TARGET_FILE:volcast_cli>;VOLCAST_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data;PYTHONDONTWRITEBYTECODE=1")
endif()
