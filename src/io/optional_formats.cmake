# Optional volume formats and image outputs: each is built when its Debian library is found and
# switches off cleanly (with a configure message) when it is not. Included by src/CMakeLists.txt
# after volcast_io is defined. Libraries are found by header + library name, not by their CMake
# packages: Debian's NIFTI and GDCM package files reference files the -dev packages do not ship.

# JSON (raw sidecars, vtk.js index.json) is a required dependency of the project anyway.
target_link_libraries(volcast_io PRIVATE nlohmann_json::nlohmann_json)

set(_io_optional ${CMAKE_CURRENT_SOURCE_DIR}/io/optional)
set(VOLCAST_IO_FORMATS_ON "")
set(VOLCAST_IO_FORMATS_OFF "")

# Imported interface targets: their include directories count as system headers, so warnings in
# third-party headers never break -Werror builds.
function(_volcast_io_imported name incdir)
  add_library(${name} INTERFACE IMPORTED)
  set_target_properties(${name} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${incdir}"
                                           INTERFACE_LINK_LIBRARIES "${ARGN}")
endfunction()

# Builds one optional reader/writer: its source, its libraries (ARGN), its VOLCAST_WITH_* switch.
function(_volcast_io_use source define label)
  target_sources(volcast_io PRIVATE ${_io_optional}/${source})
  target_link_libraries(volcast_io PRIVATE ${ARGN})
  target_compile_definitions(volcast_io PRIVATE ${define}=1)
  set(VOLCAST_IO_FORMATS_ON ${VOLCAST_IO_FORMATS_ON} "${label}" PARENT_SCOPE)
endfunction()

# NIfTI-1/2 through nifticlib (libnifti2-dev).
find_path(VOLCAST_NIFTI_INCLUDE nifti2_io.h PATH_SUFFIXES nifti)
find_library(VOLCAST_NIFTI2_LIB nifti2)
find_library(VOLCAST_ZNZ_LIB znz)
if(VOLCAST_NIFTI_INCLUDE AND VOLCAST_NIFTI2_LIB AND VOLCAST_ZNZ_LIB)
  _volcast_io_imported(volcast_nifti "${VOLCAST_NIFTI_INCLUDE}/..;${VOLCAST_NIFTI_INCLUDE}" ${VOLCAST_NIFTI2_LIB}
                       ${VOLCAST_ZNZ_LIB} ZLIB::ZLIB)
  _volcast_io_use(nifti.cpp VOLCAST_WITH_NIFTI "NIfTI (nifticlib)" volcast_nifti)
else()
  list(APPEND VOLCAST_IO_FORMATS_OFF "NIfTI (install libnifti2-dev)")
endif()

# DICOM series through GDCM (libgdcm-dev), JPEG 2000 via its OpenJPEG codec.
find_path(VOLCAST_GDCM_INCLUDE gdcmImageReader.h PATH_SUFFIXES gdcm-3.0 gdcm-3.1 gdcm-2.8)
find_library(VOLCAST_GDCM_MSFF gdcmMSFF)
find_library(VOLCAST_GDCM_DSED gdcmDSED)
find_library(VOLCAST_GDCM_COMMON gdcmCommon)
if(VOLCAST_GDCM_INCLUDE AND VOLCAST_GDCM_MSFF AND VOLCAST_GDCM_DSED AND VOLCAST_GDCM_COMMON)
  _volcast_io_imported(volcast_gdcm "${VOLCAST_GDCM_INCLUDE}" ${VOLCAST_GDCM_MSFF}
                       ${VOLCAST_GDCM_DSED} ${VOLCAST_GDCM_COMMON})
  _volcast_io_use(dicom.cpp VOLCAST_WITH_DICOM "DICOM (GDCM)" volcast_gdcm)
else()
  list(APPEND VOLCAST_IO_FORMATS_OFF "DICOM (install libgdcm-dev)")
endif()

# Multi-page TIFF through libtiff (libtiff-dev).
find_package(TIFF QUIET)
if(TIFF_FOUND)
  _volcast_io_use(tiff.cpp VOLCAST_WITH_TIFF "TIFF (libtiff)" TIFF::TIFF)
else()
  list(APPEND VOLCAST_IO_FORMATS_OFF "TIFF (install libtiff-dev)")
endif()

# OpenEXR output (libopenexr-dev) and OpenVDB input (libopenvdb-dev, which needs Imath and TBB).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(VOLCAST_OPENEXR QUIET IMPORTED_TARGET OpenEXR)
  pkg_check_modules(VOLCAST_IMATH QUIET IMPORTED_TARGET Imath)
endif()
if(VOLCAST_OPENEXR_FOUND)
  _volcast_io_use(exr.cpp VOLCAST_WITH_EXR "OpenEXR output" PkgConfig::VOLCAST_OPENEXR)
else()
  list(APPEND VOLCAST_IO_FORMATS_OFF "OpenEXR output (install libopenexr-dev)")
endif()

find_path(VOLCAST_OPENVDB_INCLUDE openvdb/openvdb.h)
find_library(VOLCAST_OPENVDB_LIB openvdb)
find_library(VOLCAST_TBB_LIB tbb)
if(VOLCAST_OPENVDB_INCLUDE AND VOLCAST_OPENVDB_LIB AND VOLCAST_TBB_LIB AND VOLCAST_IMATH_FOUND)
  _volcast_io_imported(volcast_openvdb "${VOLCAST_OPENVDB_INCLUDE}" ${VOLCAST_OPENVDB_LIB}
                       ${VOLCAST_TBB_LIB} PkgConfig::VOLCAST_IMATH)
  _volcast_io_use(vdb.cpp VOLCAST_WITH_VDB "OpenVDB (libopenvdb)" volcast_openvdb)
  target_sources(volcast_io PRIVATE ${_io_optional}/vdb_layout.cpp)
else()
  list(APPEND VOLCAST_IO_FORMATS_OFF "OpenVDB (install libopenvdb-dev)")
endif()

# Movies (volcast animate): MP4 through FFmpeg's libraries (libavcodec-dev, libavformat-dev,
# libswscale-dev, libavutil-dev). GLOBAL: the tests decode the movies with the same libraries.
if(PkgConfig_FOUND AND NOT VOLCAST_VIDEO STREQUAL "OFF")
  pkg_check_modules(VOLCAST_FFMPEG QUIET IMPORTED_TARGET GLOBAL libavcodec libavformat libswscale
                    libavutil)
endif()
if(VOLCAST_FFMPEG_FOUND)
  _volcast_io_use(video.cpp VOLCAST_WITH_VIDEO "MP4 movies (FFmpeg)" PkgConfig::VOLCAST_FFMPEG)
elseif(VOLCAST_VIDEO STREQUAL "OFF")
  list(APPEND VOLCAST_IO_FORMATS_OFF "MP4 movies (VOLCAST_VIDEO=OFF): animate writes PNG sequences only")
else()
  list(APPEND VOLCAST_IO_FORMATS_OFF
       "MP4 movies: animate writes PNG sequences only (install libavcodec-dev libavformat-dev libswscale-dev libavutil-dev)")
endif()

string(REPLACE ";" ", " _on "${VOLCAST_IO_FORMATS_ON}")
string(REPLACE ";" ", " _off "${VOLCAST_IO_FORMATS_OFF}")
message(STATUS "volcast: optional I/O on: ${_on}")
if(VOLCAST_IO_FORMATS_OFF)
  message(STATUS "volcast: optional I/O off: ${_off}")
endif()
