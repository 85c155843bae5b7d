# SPDX-License-Identifier: MIT
# `vrc serve`: a local web page over the renderers. The page (web/) is
# embedded into the binary as a generated header.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(VRC_WEB_ASSETS_H ${CMAKE_CURRENT_BINARY_DIR}/generated/host/serve/web_assets.h)
set(VRC_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web)
# The page: index.html, its style, and app.js with the modules it imports
# (each served at /NAME).
set(VRC_WEB_FILES index.html style.css app.js state.js api.js files.js mapedit.js
    view.js render.js shade.js analysis.js)
list(TRANSFORM VRC_WEB_FILES PREPEND ${VRC_WEB_DIR}/ OUTPUT_VARIABLE VRC_WEB_PATHS)
string(REPLACE ";" "|" VRC_WEB_LIST "${VRC_WEB_FILES}")
add_custom_command(
  OUTPUT ${VRC_WEB_ASSETS_H}
  COMMAND ${CMAKE_COMMAND} -DOUT=${VRC_WEB_ASSETS_H} -DDIR=${VRC_WEB_DIR}
          "-DFILES=${VRC_WEB_LIST}" -P ${VRC_WEB_DIR}/embed.cmake
  DEPENDS ${VRC_WEB_PATHS} ${VRC_WEB_DIR}/embed.cmake
  COMMENT "Embedding host/serve/web/ into web_assets.h"
  VERBATIM)
# server.cc holds the routes; request, paths, cache, maps, jobs and views
# what they call, one concern a file.
add_library(vrc_serve STATIC server.cc request.cc paths.cc cache.cc maps.cc jobs.cc
            views.cc shading.cc http_front.cc http_guard.cc assets.cc ${VRC_WEB_ASSETS_H})
target_include_directories(vrc_serve PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(vrc_serve PUBLIC vrc_analysis PkgConfig::HTTPLIB)
vrc_warnings(vrc_serve)
