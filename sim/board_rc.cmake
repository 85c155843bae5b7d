# SPDX-License-Identifier: MIT
# The ray-casting core's models and boards (rtl/raycast/vrc_rc_top.sv, issue
# 29), one a width of VRC_RC_WIDTHS (by default every one of VRC_RTL_WIDTHS),
# into the same libraries as vrc_top's. Two flavours (sim/board_rc.h):
# checked (Vvrc_rc_top_bN: the RTL's assertions and its SDRAM checker, two
# evaluations a clock, FST tracing at 1 ns a half clock, the datapath's fault
# masks (VRC_FAULT) behind the core's test ports) and render
# (Vvrc_rc_top_rnd_bN: sim/tick/vrc_rc_top_tick.sv, no assertions, no trace
# or fault, one evaluation a clock); and for the widths of
# VRC_COVERAGE_WIDTHS a coverage model (line, toggle, functional) for vrc
# regress --coverage --cores raycast. The SDRAM chip model
# (sim/sdram/sdram.cc) is compiled into vrc_sim. Included at the end of
# sim/CMakeLists.txt, after vrc_sim_models and vrc_sim exist.
set(VRC_RC_WIDTHS ${VRC_RTL_WIDTHS} CACHE STRING
    "RTL widths to build as ray-casting models (each one of VRC_RTL_WIDTHS)")
set(_vrc_rc_widths)
foreach(w ${VRC_RC_WIDTHS})
  if(w IN_LIST VRC_RTL_WIDTHS)
    list(APPEND _vrc_rc_widths ${w})
  else()
    message(STATUS "vrc: no ray-casting model of B=${w}: not in VRC_RTL_WIDTHS (${VRC_RTL_WIDTHS})")
  endif()
endforeach()
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_files.f _vrc_rc_lines)
set(_vrc_rc_rtl ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc.vlt)
foreach(f ${_vrc_rc_lines})
  if(NOT f MATCHES "^//")
    list(APPEND _vrc_rc_rtl ${PROJECT_SOURCE_DIR}/rtl/${f})
  endif()
endforeach()

set(_vrc_rc_sources)
set(_vrc_rc_decls "")
set(_vrc_rc_cases "")
set(_vrc_rc_list "")
foreach(w ${_vrc_rc_widths})
  verilate(vrc_sim_models
    SOURCES ${_vrc_rc_rtl}
    TOP_MODULE vrc_rc_top
    PREFIX Vvrc_rc_top_b${w}
    TRACE_FST
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS} +define+VRC_FAULT --timescale 1ns/1ns
                   -GAccWidth=${w})
  verilate(vrc_sim_models
    SOURCES ${_vrc_rc_rtl} ${CMAKE_CURRENT_SOURCE_DIR}/tick/vrc_rc_top_tick.sv
    TOP_MODULE vrc_rc_top_tick
    PREFIX Vvrc_rc_top_rnd_b${w}
    VERILATOR_ARGS ${VRC_VERILATOR_RENDER_ARGS} -GAccWidth=${w})
  set(VRC_W ${w})
  configure_file(board_rc_width.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_rc_b${w}.cc @ONLY)
  # Its folder for its board alone: the models' fixed include list
  # (model_includes.cmake) stays as it is, so no other model recompiles.
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/board_rc_b${w}.cc PROPERTIES
    INCLUDE_DIRECTORIES "${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/vrc_sim_models.dir/Vvrc_rc_top_b${w}.dir;${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/vrc_sim_models.dir/Vvrc_rc_top_rnd_b${w}.dir")
  list(APPEND _vrc_rc_sources ${CMAKE_CURRENT_BINARY_DIR}/board_rc_b${w}.cc)
  string(APPEND _vrc_rc_decls "std::unique_ptr<Board> MakeBoardRcB${w}(bool render);\n")
  string(APPEND _vrc_rc_cases "    case ${w}: return MakeBoardRcB${w}(render);\n")
  string(APPEND _vrc_rc_list "${w}, ")
endforeach()
# The coverage models (sim/CMakeLists.txt's vrc_sim_cov_models, its
# runtime vrc_sim_models').
set(_vrc_rc_cov_decls "")
set(_vrc_rc_cov_cases "")
set(_vrc_rc_cov_list "")
foreach(w ${_vrc_cov_widths})
  if(NOT w IN_LIST _vrc_rc_widths)
    continue()
  endif()
  verilate(vrc_sim_cov_models
    SOURCES ${_vrc_rc_rtl}
    TOP_MODULE vrc_rc_top
    PREFIX Vvrc_rc_top_cov_b${w}
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS} +define+VRC_FUNC_COVER --coverage-line
                   --coverage-toggle --coverage-user -GAccWidth=${w})
  set(VRC_W ${w})
  configure_file(board_rc_cov_width.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_rc_cov_b${w}.cc @ONLY)
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/board_rc_cov_b${w}.cc PROPERTIES
    INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/vrc_sim_cov_models.dir/Vvrc_rc_top_cov_b${w}.dir)
  list(APPEND _vrc_rc_sources ${CMAKE_CURRENT_BINARY_DIR}/board_rc_cov_b${w}.cc)
  string(APPEND _vrc_rc_cov_decls "std::unique_ptr<Board> MakeBoardRcCovB${w}();\n")
  string(APPEND _vrc_rc_cov_cases "    case ${w}: return MakeBoardRcCovB${w}();\n")
  string(APPEND _vrc_rc_cov_list "${w}, ")
endforeach()
if(_vrc_rc_cov_list)
  # verilate() listed the runtime again: its coverage part only, as above.
  get_target_property(_vrc_cov_srcs vrc_sim_cov_models SOURCES)
  set(_vrc_cov_keep)
  foreach(src ${_vrc_cov_srcs})
    if(src MATCHES "/include/verilated[a-z_]*\\.cpp$" AND NOT src MATCHES "/verilated_cov\\.cpp$")
      continue()
    endif()
    list(APPEND _vrc_cov_keep ${src})
  endforeach()
  list(REMOVE_DUPLICATES _vrc_cov_keep)
  set_property(TARGET vrc_sim_cov_models PROPERTY SOURCES ${_vrc_cov_keep})
  vrc_fix_model_includes(vrc_sim_cov_models)
endif()
set(VRC_BOARD_RC_COV_DECLS "${_vrc_rc_cov_decls}")
set(VRC_BOARD_RC_COV_CASES "${_vrc_rc_cov_cases}")
set(VRC_BOARD_RC_COV_LIST "${_vrc_rc_cov_list}")
set(VRC_BOARD_RC_DECLS "${_vrc_rc_decls}")
set(VRC_BOARD_RC_CASES "${_vrc_rc_cases}")
set(VRC_BOARD_RC_LIST "${_vrc_rc_list}")
configure_file(board_rc_registry.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_rc_registry.cc @ONLY)
target_sources(vrc_sim PRIVATE ${_vrc_rc_sources} ${CMAKE_CURRENT_BINARY_DIR}/board_rc_registry.cc
               ${PROJECT_SOURCE_DIR}/sim/sdram/sdram.cc)
