# SPDX-License-Identifier: MIT
# The board as a SystemC/TLM-2.0 system: the TLM board around Verilated
# C++ models of the 1998 top and the improved top of rtl/improved/.

pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET GLOBAL systemc)
# For `vrc --version` (host/cli/).
set(VRC_SYSTEMC_VERSION ${SYSTEMC_VERSION} CACHE INTERNAL "SystemC version vrc is built with")

# Widths with a SystemC model of each organisation (a subset of the C++
# models' widths by default: every one costs two Verilator builds).
set(VRC_SC_WIDTHS 8 12 16 CACHE STRING "RTL widths to build as SystemC boards")

file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/improved/vrc_imp_files.f _vrc_imp_files)
set(VRC_IMP_RTL_SOURCES ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt)
foreach(f ${_vrc_imp_files})
  list(APPEND VRC_IMP_RTL_SOURCES ${PROJECT_SOURCE_DIR}/rtl/${f})
endforeach()
set(VRC_IMP_RTL_SOURCES ${VRC_IMP_RTL_SOURCES} PARENT_SCOPE)

# The boards clock Verilated C++ models through their documented API
# (sim/systemc/sc_board_impl.h): the paper board the checked vrc_top of
# sim/ (every SystemC width must be one of VRC_RTL_WIDTHS), the improved
# board vrc_imp_top, verilated here with assertions.
add_library(vrc_sc_models STATIC)
target_include_directories(vrc_sc_models PRIVATE ${PROJECT_SOURCE_DIR})
foreach(w ${VRC_SC_WIDTHS})
  if(NOT w IN_LIST VRC_RTL_WIDTHS)
    message(FATAL_ERROR "VRC_SC_WIDTHS: ${w} is not one of VRC_RTL_WIDTHS (${VRC_RTL_WIDTHS})")
  endif()
  verilate(vrc_sc_models
    SOURCES ${VRC_IMP_RTL_SOURCES}
    TOP_MODULE vrc_imp_top
    PREFIX Vvrc_imp_top_b${w}
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS} -GAccWidth=${w})
endforeach()
# The Verilated runtime (verilated.cpp, ...) is already in vrc_sim_models:
# linked once, from there.
get_target_property(_vrc_sc_srcs vrc_sc_models SOURCES)
list(FILTER _vrc_sc_srcs EXCLUDE REGEX "verilator/include/.*\\.cpp$")
set_property(TARGET vrc_sc_models PROPERTY SOURCES ${_vrc_sc_srcs})
target_link_libraries(vrc_sc_models PUBLIC vrc_sim_models)
set_target_properties(vrc_sc_models PROPERTIES SYSTEM ON)
# The same include folders whatever widths are built (sim/model_includes.cmake).
vrc_fix_model_includes(vrc_sc_models)

# The boards: one translation unit a (organisation, width), and a registry.
set(_vrc_sc_sources)
set(_vrc_decls "")
set(_vrc_paper_cases "")
set(_vrc_improved_cases "")
set(_vrc_list "")
foreach(w ${VRC_SC_WIDTHS})
  set(VRC_W ${w})
  foreach(org paper improved)
    set(VRC_ORG ${org})
    if(org STREQUAL "paper")
      set(VRC_PREFIX Vvrc_top_chk_b${w})
    else()
      set(VRC_PREFIX Vvrc_imp_top_b${w})
    endif()
    if(org STREQUAL "paper")
      set(VRC_ORG_ENUM Paper)
      set(VRC_SLACK 0)
    else()
      set(VRC_ORG_ENUM Improved)
      set(VRC_SLACK 2)
    endif()
    configure_file(sc_board_model.cc.in
                   ${CMAKE_CURRENT_BINARY_DIR}/sc_board_${org}_b${w}.cc @ONLY)
    list(APPEND _vrc_sc_sources ${CMAKE_CURRENT_BINARY_DIR}/sc_board_${org}_b${w}.cc)
    string(APPEND _vrc_decls "std::unique_ptr<ScBoard> MakeScBoard_${org}_b${w}(const std::string&, double);\n")
  endforeach()
  string(APPEND _vrc_paper_cases "      case ${w}: return MakeScBoard_paper_b${w}(name, clock_hz);\n")
  string(APPEND _vrc_improved_cases "    case ${w}: return MakeScBoard_improved_b${w}(name, clock_hz);\n")
  string(APPEND _vrc_list "${w}, ")
endforeach()
set(VRC_SC_DECLS "${_vrc_decls}")
set(VRC_SC_PAPER_CASES "${_vrc_paper_cases}")
set(VRC_SC_IMPROVED_CASES "${_vrc_improved_cases}")
set(VRC_SC_LIST "${_vrc_list}")
configure_file(sc_board_registry.cc.in ${CMAKE_CURRENT_BINARY_DIR}/sc_board_registry.cc @ONLY)

add_library(vrc_sc STATIC sc_board.cc sc_board_rc.cc ${_vrc_sc_sources}
            ${CMAKE_CURRENT_BINARY_DIR}/sc_board_registry.cc)
target_include_directories(vrc_sc PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vrc_sc PUBLIC vrc_sc_models vrc_sim PkgConfig::SYSTEMC)
vrc_warnings(vrc_sc)

# The ray-casting board's timing model (issue 29): SystemC threads over the
# SDRAM controller's timing model, no RTL.
add_library(vrc_sc_raycast STATIC sc_raycast.cc)
target_include_directories(vrc_sc_raycast PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vrc_sc_raycast PUBLIC vrc_sdram PkgConfig::SYSTEMC)
vrc_warnings(vrc_sc_raycast)
