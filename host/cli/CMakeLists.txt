# SPDX-License-Identifier: MIT
# The `vrc` command, at the top: options in, calls of the layers below.
# Built as build/host/vrc, beside the OpenImageIO module.
add_executable(vrc
  main.cc
  suggest.cc
  cmd_generate.cc
  cmd_import.cc
  cmd_info.cc
  cmd_histogram.cc
  cmd_map.cc
  cmd_render.cc
  cmd_orbit.cc
  render_args.cc
  cmd_compare.cc
  compare_gtkw.cc
  cmd_analyze.cc
  cmd_bench.cc
  cmd_sheet.cc
  cmd_export.cc
  cmd_regress.cc
  volume_args.cc
  option_guard.cc
)
set_target_properties(vrc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/host)
# What `vrc --version` prints: the project's version and the tools it was
# built with.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/vrc_version.h @ONLY)
target_include_directories(vrc PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
if(VRC_BUILD_VIEWER)
  target_sources(vrc PRIVATE cmd_serve.cc)
  target_link_libraries(vrc PRIVATE vrc_serve)
  target_compile_definitions(vrc PRIVATE VRC_HAVE_VIEWER=1)
endif()
target_link_libraries(vrc PRIVATE vrc_analysis vrc_parallel vrc_engines vrc_io vrc_core
                      CLI11::CLI11)
if(VRC_HAVE_OIIO)
  add_dependencies(vrc vrc_image_oiio)
endif()
if(VRC_LTO)
  # The render models and the board were compiled for it (sim/CMakeLists.txt).
  target_link_options(vrc PRIVATE -flto=auto)
endif()
vrc_warnings(vrc)
