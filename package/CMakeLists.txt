# The C++ package: libvolcast.so (the static libraries of src/, whole), the public headers, the CLI,
# an exported CMake package (find_package(volcast CONFIG) -> volcast::volcast) and volcast.pc.
# A shared library keeps the private dependencies (libpng, OpenMP, GDCM, CUDA, ...) out of the
# consumer's link line: consumers see include/volcast and one library.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The objects of the libraries that implement include/volcast, all of them (so every public
# function is kept); linking volcast_api brings the rest (backends, accel) and the dependencies.
# volcast_dist: distributed.h (MPI and IceT when the build has them, else its refusals).
add_library(volcast_shared SHARED libvolcast.cpp $<TARGET_OBJECTS:volcast_api>
            $<TARGET_OBJECTS:volcast_model> $<TARGET_OBJECTS:volcast_io>
            $<TARGET_OBJECTS:volcast_series> $<TARGET_OBJECTS:volcast_animate>
            $<TARGET_OBJECTS:volcast_dist> $<TARGET_OBJECTS:volcast_dist_plan>)
target_link_libraries(volcast_shared PRIVATE volcast_api volcast_dist volcast_warnings)
target_include_directories(volcast_shared PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(volcast_shared PUBLIC cxx_std_20)  # the headers use C++20
set_target_properties(volcast_shared PROPERTIES
  OUTPUT_NAME volcast EXPORT_NAME volcast VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  INSTALL_RPATH_USE_LINK_PATH ON)  # e.g. libcudart outside the system's library folders

install(TARGETS volcast_shared EXPORT volcastTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set_target_properties(volcast_cli PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS volcast_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/volcast DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/volcast)
install(EXPORT volcastTargets NAMESPACE volcast:: DESTINATION ${_cmake_dir})
configure_package_config_file(volcastConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/volcastConfig.cmake
                              INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/volcastConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/volcastConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/volcastConfigVersion.cmake DESTINATION ${_cmake_dir})

# pkg-config: the prefix is found from the .pc file's own place, so `cmake --install --prefix DIR`
# gives a working file wherever DIR is.
set(_pc_prefix "${CMAKE_INSTALL_PREFIX}")
if(NOT IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  file(RELATIVE_PATH _pc_up "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
  string(REGEX REPLACE "/$" "" _pc_up "${_pc_up}")
  set(_pc_prefix "\${pcfiledir}/${_pc_up}")
endif()
configure_file(volcast.pc.in ${CMAKE_CURRENT_BINARY_DIR}/volcast.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/volcast.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
