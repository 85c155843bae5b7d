# SPDX-License-Identifier: MIT
# The improved core's models and boards (rtl/improved/: the shading stage and
# MIP), one a width of VRC_IMP_WIDTHS (by default every one of
# VRC_RTL_WIDTHS), into the same libraries as vrc_top's. One flavour: the
# checked one (assertions, FST tracing, the fault port and the sequencer's
# sample strobes, sim/board_imp_impl.h). Included at the end of
# sim/CMakeLists.txt, after vrc_sim_models and vrc_sim exist.
set(VRC_IMP_WIDTHS ${VRC_RTL_WIDTHS} CACHE STRING
    "RTL widths to build as improved-core models (each one of VRC_RTL_WIDTHS)")
set(_vrc_imp_widths)
foreach(w ${VRC_IMP_WIDTHS})
  if(w IN_LIST VRC_RTL_WIDTHS)
    list(APPEND _vrc_imp_widths ${w})
  else()
    message(STATUS "vrc: no improved model of B=${w}: not in VRC_RTL_WIDTHS (${VRC_RTL_WIDTHS})")
  endif()
endforeach()
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/improved/vrc_imp_files.f _vrc_imp_files)
set(_vrc_imp_rtl ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt)
foreach(f ${_vrc_imp_files})
  list(APPEND _vrc_imp_rtl ${PROJECT_SOURCE_DIR}/rtl/${f})
endforeach()

set(_vrc_imp_sources)
set(_vrc_imp_decls "")
set(_vrc_imp_cases "")
set(_vrc_imp_list "")
foreach(w ${_vrc_imp_widths})
  verilate(vrc_sim_models
    SOURCES ${_vrc_imp_rtl}
    TOP_MODULE vrc_imp_top
    PREFIX Vvrc_imp_top_chk_b${w}
    TRACE_FST
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS} +define+VRC_FAULT --timescale 1ns/1ns
                   -GAccWidth=${w})
  set(VRC_W ${w})
  configure_file(board_imp_width.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_imp_b${w}.cc @ONLY)
  list(APPEND _vrc_imp_sources ${CMAKE_CURRENT_BINARY_DIR}/board_imp_b${w}.cc)
  string(APPEND _vrc_imp_decls "std::unique_ptr<Board> MakeBoardImpB${w}();\n")
  string(APPEND _vrc_imp_cases "    case ${w}: return MakeBoardImpB${w}();\n")
  string(APPEND _vrc_imp_list "${w}, ")
endforeach()
set(VRC_BOARD_IMP_DECLS "${_vrc_imp_decls}")
set(VRC_BOARD_IMP_CASES "${_vrc_imp_cases}")
set(VRC_BOARD_IMP_LIST "${_vrc_imp_list}")
configure_file(board_imp_registry.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_imp_registry.cc @ONLY)
target_sources(vrc_sim PRIVATE ${_vrc_imp_sources}
               ${CMAKE_CURRENT_BINARY_DIR}/board_imp_registry.cc)
