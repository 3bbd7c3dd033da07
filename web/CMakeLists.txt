# The browser viewer: `volcast serve` (HTTP + WebSocket on Boost.Beast, JPEG through libturbojpeg,
# lossless frames through libpng) and the page it serves, embedded in the binary.
# Switches itself off, saying why, when Boost.Beast or TurboJPEG is missing.
option(VOLCAST_WEB "Build the browser viewer (volcast serve) when its libraries are found" ON)
if(NOT VOLCAST_WEB)
  message(STATUS "volcast: web viewer OFF (VOLCAST_WEB=OFF)")
  return()
endif()

find_package(Boost 1.70 QUIET)
find_path(VOLCAST_TURBOJPEG_INCLUDE_DIR turbojpeg.h)
find_library(VOLCAST_TURBOJPEG_LIBRARY NAMES turbojpeg)
set(_web_missing "")
if(NOT Boost_FOUND OR NOT EXISTS "${Boost_INCLUDE_DIRS}/boost/beast.hpp")
  list(APPEND _web_missing "Boost.Beast (Debian: libboost-dev)")
endif()
if(NOT VOLCAST_TURBOJPEG_INCLUDE_DIR OR NOT VOLCAST_TURBOJPEG_LIBRARY)
  list(APPEND _web_missing "TurboJPEG (Debian: libturbojpeg0-dev)")
endif()
if(_web_missing)
  list(JOIN _web_missing ", " _web_missing_text)
  message(STATUS "volcast: web viewer OFF (missing ${_web_missing_text}); `volcast serve` is not built")
  return()
endif()
message(STATUS "volcast: web viewer ON (Boost ${Boost_VERSION}, ${VOLCAST_TURBOJPEG_LIBRARY})")

add_library(volcast_turbojpeg INTERFACE)
target_include_directories(volcast_turbojpeg SYSTEM INTERFACE ${VOLCAST_TURBOJPEG_INCLUDE_DIR})
target_link_libraries(volcast_turbojpeg INTERFACE ${VOLCAST_TURBOJPEG_LIBRARY})

# The page (web/page/**) is embedded into the binary at build time, so the server can only ever
# serve its own files.
file(GLOB_RECURSE VOLCAST_PAGE_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/page/*.html ${CMAKE_CURRENT_SOURCE_DIR}/page/*.js
     ${CMAKE_CURRENT_SOURCE_DIR}/page/*.css ${CMAKE_CURRENT_SOURCE_DIR}/page/*.svg)
set(_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/page_assets_data.cpp)
add_custom_command(
  OUTPUT ${_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DPAGE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/page -DOUTPUT=${_assets_cpp}
          "-DFILES=${VOLCAST_PAGE_FILES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_page.cmake
  DEPENDS ${VOLCAST_PAGE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_page.cmake
  COMMENT "Embedding the web viewer's page"
  VERBATIM)

# volcast_web_core: everything but the CLI command (the unit tests link it).
add_library(volcast_web_core STATIC
  server/histogram.cpp server/image_encode.cpp server/protocol.cpp server/rate_limiter.cpp
  server/render_service.cpp server/view_state.cpp server/http_server.cpp server/page_assets.cpp
  ${_assets_cpp})
target_include_directories(volcast_web_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(volcast_web_core
  PUBLIC volcast::volcast Boost::headers Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json volcast_turbojpeg PNG::PNG volcast_warnings)
# Beast and Asio on one io thread; no deprecated Asio interfaces.
target_compile_definitions(volcast_web_core PUBLIC BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)

# volcast_web: the self-registering `serve` command, linked whole-archive into the CLI.
add_library(volcast_web STATIC server/cmd_serve.cpp)
target_include_directories(volcast_web PRIVATE ${PROJECT_SOURCE_DIR}/apps/volcast)
target_link_libraries(volcast_web PUBLIC volcast_web_core PRIVATE CLI11::CLI11 volcast_warnings)

# A scripted WebSocket client (no browser): latency and load measurements, here and on the GPU
# machine.
add_executable(volcast_ws_client tools/ws_client.cpp)
set_target_properties(volcast_ws_client PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(volcast_ws_client PRIVATE Boost::headers Threads::Threads
                      nlohmann_json::nlohmann_json volcast_turbojpeg volcast_warnings)
target_compile_definitions(volcast_ws_client PRIVATE BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
