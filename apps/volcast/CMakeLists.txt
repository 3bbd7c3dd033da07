file(GLOB VOLCAST_APP_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(volcast_cli ${VOLCAST_APP_SOURCES})
set_target_properties(volcast_cli PROPERTIES OUTPUT_NAME volcast RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(volcast_cli PRIVATE volcast::volcast volcast_dist CLI11::CLI11 volcast_warnings)
# The web viewer's `serve` command registers itself from its own library (whole archive, so its
# static registration object is kept).
if(TARGET volcast_web)
  target_link_libraries(volcast_cli PRIVATE $<LINK_LIBRARY:WHOLE_ARCHIVE,volcast_web>)
endif()
