# The PC side: volumes, map tables, renderers, the PCI driver, the command.
add_library(vrc_host STATIC
  atomic_file.cc
  auto_map.cc
  export.cc
  load_volume.cc
  orientation.cc
  view_fit.cc
  generate.cc
  import_decode.cc
  import_file.cc
  import_meta.cc
  import_nifti.cc
  import_nrrd.cc
  import_nrrd_data.cc
  import_raw.cc
  import_slices.cc
  import_util.cc
  datapath.cc
  geometry.cc
  histogram.cc
  image.cc
  image_io.cc
  image_png.cc
  map_table.cc
  plot.cc
  progress.cc
  renderer.cc
  software_renderer.cc
  thread_pool.cc
  empty_space.cc
  analysis.cc
  bench.cc
  volume.cc
  pci_driver.cc
  rtl_engine.cc
  rtl_il_engine.cc
  bus_timing.cc
)
target_link_libraries(vrc_host PUBLIC nlohmann_json::nlohmann_json
                      ZLIB::ZLIB Threads::Threads PNG::PNG ${CMAKE_DL_LIBS})
# NRRD's bzip2 encoding; NIfTI-1/-2 headers through nifti_clib (issue 15).
find_package(BZip2 REQUIRED)
# (Debian 12's NIFTIConfig.cmake names files under /usr/lib that are not
# there, so the library is found by hand.)
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
target_include_directories(vrc_host PRIVATE ${NIFTI_INCLUDE_DIR})
target_link_libraries(vrc_host PRIVATE BZip2::BZip2 ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY} m)
# OpenImageIO (some 260 shared libraries) lives in a module that image_io.cc
# dlopen()s on first use only (TIFF, EXR, reading); PNG output never loads it.
add_library(vrc_image_oiio MODULE image_oiio.cc)
target_link_libraries(vrc_image_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(vrc_image_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                VISIBILITY_INLINES_HIDDEN ON)
vrc_warnings(vrc_image_oiio)
target_compile_definitions(vrc_host PRIVATE
                           VRC_IMAGE_MODULE_DEFAULT="$<TARGET_FILE:vrc_image_oiio>")
add_dependencies(vrc_host vrc_image_oiio)
# The RTL engine drives the Verilated board models of sim/.
target_link_libraries(vrc_host PUBLIC vrc_sim)
vrc_warnings(vrc_host)

add_executable(vrc
  cli/main.cc
  cli/cmd_generate.cc
  cli/cmd_import.cc
  cli/cmd_info.cc
  cli/cmd_histogram.cc
  cli/cmd_map.cc
  cli/cmd_render.cc
  cli/cmd_compare.cc
  cli/cmd_analyze.cc
  cli/cmd_bench.cc
  cli/cmd_sheet.cc
  cli/cmd_serve.cc
  cli/cmd_export.cc
  cli/volume_args.cc
  cli/option_guard.cc
)
target_link_libraries(vrc PRIVATE vrc_host CLI11::CLI11)
add_dependencies(vrc vrc_image_oiio)
if(VRC_LTO)
  # The render models and the board were compiled for it (sim/CMakeLists.txt).
  target_link_options(vrc PRIVATE -flto=auto)
endif()
vrc_warnings(vrc)

# The SystemC engine: the host driver as a TLM-2.0 initiator of the SystemC
# board model of sim/systemc/ (kept out of vrc_host: only it needs SystemC).
add_library(vrc_host_systemc STATIC systemc_engine.cc)
target_link_libraries(vrc_host_systemc PUBLIC vrc_host vrc_sc)
vrc_warnings(vrc_host_systemc)
target_link_libraries(vrc PRIVATE vrc_host_systemc)

# `vrc serve`: a local web page over the renderers. The page (host/web/) is
# embedded into the binary as a generated header.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(VRC_WEB_ASSETS_H ${CMAKE_CURRENT_BINARY_DIR}/generated/host/web_assets.h)
set(VRC_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web)
add_custom_command(
  OUTPUT ${VRC_WEB_ASSETS_H}
  COMMAND ${CMAKE_COMMAND} -DOUT=${VRC_WEB_ASSETS_H}
          "-DASSETS=kWebIndexHtml=${VRC_WEB_DIR}/index.html|kWebAppJs=${VRC_WEB_DIR}/app.js|kWebStyleCss=${VRC_WEB_DIR}/style.css"
          -P ${VRC_WEB_DIR}/embed.cmake
  DEPENDS ${VRC_WEB_DIR}/index.html ${VRC_WEB_DIR}/app.js ${VRC_WEB_DIR}/style.css
          ${VRC_WEB_DIR}/embed.cmake
  COMMENT "Embedding host/web/ into web_assets.h"
  VERBATIM)
add_library(vrc_server STATIC server.cc http_front.cc http_guard.cc ${VRC_WEB_ASSETS_H})
target_include_directories(vrc_server PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(vrc_server PUBLIC vrc_host PkgConfig::HTTPLIB)
vrc_warnings(vrc_server)
target_link_libraries(vrc PRIVATE vrc_server)
