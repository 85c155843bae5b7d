# SPDX-License-Identifier: MIT
# The Verilated models of rtl/, the SRAM chip models and the board wrapper.

include(model_includes.cmake)
# The board SDRAM's chip model (issue 29: the ray-casting core's volume).
add_subdirectory(sdram)

# The RTL as Verilator reads it: the waiver file, then rtl/vrc_files.f.
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/vrc_files.f _vrc_rtl_files)
set(VRC_RTL_SOURCES ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt)
foreach(f ${_vrc_rtl_files})
  list(APPEND VRC_RTL_SOURCES ${PROJECT_SOURCE_DIR}/rtl/${f})
endforeach()
set(VRC_RTL_SOURCES ${VRC_RTL_SOURCES} PARENT_SCOPE)

# Flags of every Verilated model: optimised, lint on. Each model of vrc_top
# is built in two flavours (sim/board.h ModelFlavour): "checked" with the
# RTL's assertions, FST tracing and the simulation-only fault port, which
# the tests, traces and fault injection use; "render" without any of them
# (--no-assert), for renders that want speed.
set(VRC_VERILATOR_BASE_ARGS -Wall -O3 --x-assign fast --x-initial fast)
set(VRC_VERILATOR_ARGS ${VRC_VERILATOR_BASE_ARGS} --assert +define+VRC_ASSERT)
# The checked flavour's simulation-only ports (rtl/vrc_top.sv: the fault
# port, and the software's expected accumulators beside the registers in a
# waveform) and its time unit: the board advances the context's time by
# one (1 ns) a half clock, so cycle n's rising edge is at 2n ns in a trace.
set(VRC_VERILATOR_CHECKED_ARGS ${VRC_VERILATOR_ARGS} +define+VRC_FAULT +define+VRC_EXPECT
    --timescale 1ns/1ns)
# The render flavour's top is a simulation-only wrapper of the core
# (sim/tick/): one eval() a clock instead of two.
set(VRC_VERILATOR_RENDER_ARGS ${VRC_VERILATOR_BASE_ARGS} --no-assert
    -I${CMAKE_CURRENT_SOURCE_DIR}/tick)
set(VRC_VERILATOR_ARGS ${VRC_VERILATOR_ARGS} PARENT_SCOPE)
set(VRC_VERILATOR_BASE_ARGS ${VRC_VERILATOR_BASE_ARGS} PARENT_SCOPE)
set(VRC_VERILATOR_CHECKED_ARGS ${VRC_VERILATOR_CHECKED_ARGS} PARENT_SCOPE)
set(VRC_VERILATOR_RENDER_ARGS ${VRC_VERILATOR_RENDER_ARGS} PARENT_SCOPE)

# One library holds every width and flavour, so the Verilated runtime
# (verilated.cpp, verilated_fst_c.cpp, ...) is compiled and linked once.
add_library(vrc_sim_models STATIC)
# The tree's include root first, as on every target of the tree (the
# Verilated sources need none of it; the compile lines stay the same).
target_include_directories(vrc_sim_models PRIVATE ${PROJECT_SOURCE_DIR})
foreach(w ${VRC_RTL_WIDTHS})
  verilate(vrc_sim_models
    SOURCES ${VRC_RTL_SOURCES}
    TOP_MODULE vrc_top
    PREFIX Vvrc_top_chk_b${w}
    TRACE_FST
    VERILATOR_ARGS ${VRC_VERILATOR_CHECKED_ARGS} -GAccWidth=${w})
  verilate(vrc_sim_models
    SOURCES ${VRC_RTL_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/tick/vrc_top_tick.sv
    TOP_MODULE vrc_top_tick
    PREFIX Vvrc_top_b${w}
    VERILATOR_ARGS ${VRC_VERILATOR_RENDER_ARGS} -GAccWidth=${w})
endforeach()
target_link_libraries(vrc_sim_models PUBLIC Threads::Threads ZLIB::ZLIB)

# Link-time optimisation of the render flavour's models, the Verilated
# runtime and the board (the `vrc` executable links with it, host/): the
# model's eval() and its region functions inline into the board's clock
# loop (docs/VERILATOR.md has the instructions a sample with and without).
# Fat objects, so the tests link the same libraries without LTO.
option(VRC_LTO "link-time optimisation of the render models, the board and vrc" ON)
if(VRC_LTO)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT _vrc_ipo OUTPUT _vrc_ipo_log LANGUAGES CXX)
  if(NOT _vrc_ipo)
    message(WARNING "VRC_LTO: the compiler cannot do link-time optimisation; off")
    set(VRC_LTO OFF CACHE BOOL "" FORCE)
  endif()
endif()
set(VRC_LTO_COMPILE -flto=auto -ffat-lto-objects)
set(VRC_LTO_COMPILE ${VRC_LTO_COMPILE} PARENT_SCOPE)
set(VRC_LTO ${VRC_LTO} PARENT_SCOPE)
# Consumers see the Verilated headers as system headers: the project's
# -Werror does not apply to Verilator's own code.
set_target_properties(vrc_sim_models PROPERTIES SYSTEM ON)

# The coverage flavour (`vrc regress --coverage`): vrc_top with Verilator's
# line, toggle and functional coverage (the rtl/ cover statements under
# VRC_FUNC_COVER) and its assertions, for the widths of VRC_COVERAGE_WIDTHS only
# (a model with toggle coverage is large to compile). Its own library, whose
# Verilated runtime is vrc_sim_models' but for the coverage part.
option(VRC_REGRESS_COVERAGE "coverage models for vrc regress --coverage" ${VRC_BUILD_TESTS})
set(VRC_COVERAGE_WIDTHS 12 CACHE STRING "widths with a coverage model (vrc regress --coverage)")
set(_vrc_cov_widths)
if(VRC_REGRESS_COVERAGE)
  foreach(w ${VRC_COVERAGE_WIDTHS})
    # A width not built at all gets no coverage model either (a build of
    # a few widths stays configurable); --coverage says which widths have one.
    if(w IN_LIST VRC_RTL_WIDTHS)
      list(APPEND _vrc_cov_widths ${w})
    else()
      message(STATUS "vrc: no coverage model of B=${w}: not in VRC_RTL_WIDTHS (${VRC_RTL_WIDTHS})")
    endif()
  endforeach()
endif()
if(_vrc_cov_widths)
  add_library(vrc_sim_cov_models STATIC)
  target_include_directories(vrc_sim_cov_models PRIVATE ${PROJECT_SOURCE_DIR})
  foreach(w ${_vrc_cov_widths})
    verilate(vrc_sim_cov_models
      SOURCES ${VRC_RTL_SOURCES}
      TOP_MODULE vrc_top
      PREFIX Vvrc_top_cov_b${w}
      VERILATOR_ARGS ${VRC_VERILATOR_ARGS} +define+VRC_FUNC_COVER --coverage-line
                     --coverage-toggle --coverage-user -GAccWidth=${w})
  endforeach()
  # The runtime once (vrc_sim_models has it): keep only its coverage part.
  get_target_property(_vrc_cov_srcs vrc_sim_cov_models SOURCES)
  set(_vrc_cov_keep)
  foreach(src ${_vrc_cov_srcs})
    if(src MATCHES "/include/verilated[a-z_]*\\.cpp$" AND NOT src MATCHES "/verilated_cov\\.cpp$")
      continue()
    endif()
    list(APPEND _vrc_cov_keep ${src})
  endforeach()
  set_property(TARGET vrc_sim_cov_models PROPERTY SOURCES ${_vrc_cov_keep})
  target_link_libraries(vrc_sim_cov_models PUBLIC vrc_sim_models)
  set_target_properties(vrc_sim_cov_models PROPERTIES SYSTEM ON)
  # Build-tree only headers, the fixed list (model_includes.cmake).
  vrc_fix_model_includes(vrc_sim_cov_models)
endif()

# The board: one translation unit a width, and a registry of them.
set(_vrc_board_sources)
set(_vrc_decls "")
set(_vrc_cases "")
set(_vrc_list "")
foreach(w ${VRC_RTL_WIDTHS})
  set(VRC_W ${w})
  configure_file(board_width.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_b${w}.cc @ONLY)
  list(APPEND _vrc_board_sources ${CMAKE_CURRENT_BINARY_DIR}/board_b${w}.cc)
  string(APPEND _vrc_decls "std::unique_ptr<Board> MakeBoardB${w}(ModelFlavour);\n")
  string(APPEND _vrc_cases "    case ${w}: return MakeBoardB${w}(flavour);\n")
  string(APPEND _vrc_list "${w}, ")
endforeach()
set(_vrc_cov_decls "")
set(_vrc_cov_cases "")
set(_vrc_cov_list "")
foreach(w ${_vrc_cov_widths})
  set(VRC_W ${w})
  configure_file(board_cov_width.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_cov_b${w}.cc @ONLY)
  list(APPEND _vrc_board_sources ${CMAKE_CURRENT_BINARY_DIR}/board_cov_b${w}.cc)
  string(APPEND _vrc_cov_decls "std::unique_ptr<Board> MakeBoardCovB${w}();\n")
  string(APPEND _vrc_cov_cases "      case ${w}: return MakeBoardCovB${w}();\n")
  string(APPEND _vrc_cov_list "${w}, ")
endforeach()
set(VRC_BOARD_COV_DECLS "${_vrc_cov_decls}")
set(VRC_BOARD_COV_CASES "${_vrc_cov_cases}")
set(VRC_BOARD_COV_LIST "${_vrc_cov_list}")
set(VRC_BOARD_DECLS "${_vrc_decls}")
set(VRC_BOARD_CASES "${_vrc_cases}")
set(VRC_BOARD_LIST "${_vrc_list}")
configure_file(board_registry.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_registry.cc @ONLY)

add_library(vrc_sim STATIC sram.cc ${_vrc_board_sources}
            ${CMAKE_CURRENT_BINARY_DIR}/board_registry.cc)
target_include_directories(vrc_sim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vrc_sim PUBLIC vrc_sim_models vrc_regmap)
if(_vrc_cov_widths)
  target_link_libraries(vrc_sim PUBLIC vrc_sim_cov_models)
endif()
vrc_warnings(vrc_sim)
if(VRC_LTO)
  target_compile_options(vrc_sim PRIVATE ${VRC_LTO_COMPILE})
endif()
include(board_il.cmake)
include(board_imp.cmake)
include(board_rc.cmake)

# After board_il.cmake, board_imp.cmake and board_rc.cmake: their models are in vrc_sim_models too.
if(VRC_LTO)
  get_target_property(_vrc_model_srcs vrc_sim_models SOURCES)
  # (Once each: every verilate() lists the runtime again, and its options
  # must not grow with the number of widths, or adding one recompiles it.)
  list(REMOVE_DUPLICATES _vrc_model_srcs)
  foreach(src ${_vrc_model_srcs})
    if(src MATCHES "/Vvrc_top_(il_)?b[0-9]+\\.dir/.*\\.cpp$" OR
       src MATCHES "include/verilated\\.cpp$")
      set_property(SOURCE ${src} APPEND PROPERTY COMPILE_OPTIONS ${VRC_LTO_COMPILE})
    endif()
  endforeach()
endif()

# The models' headers (Verilator's output folders and its runtime) are for
# this tree only: an installed vrc::board links the models but includes none
# of them (sim/board.h names no Verilated type), so they are build-tree only;
# and the same list whatever widths are built (model_includes.cmake).
vrc_fix_model_includes(vrc_sim_models)
