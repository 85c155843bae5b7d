# The Verilated models of rtl/, the SRAM chip models and the board wrapper.

# The RTL as Verilator reads it: the waiver file, then rtl/vrc_files.f.
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/vrc_files.f _vrc_rtl_files)
set(VRC_RTL_SOURCES ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt)
foreach(f ${_vrc_rtl_files})
  list(APPEND VRC_RTL_SOURCES ${PROJECT_SOURCE_DIR}/rtl/${f})
endforeach()
set(VRC_RTL_SOURCES ${VRC_RTL_SOURCES} PARENT_SCOPE)

# Flags of every Verilated model: optimised, assertions on, FST compiled in.
set(VRC_VERILATOR_ARGS -Wall -O3 --x-assign fast --x-initial fast
    --assert +define+VRC_ASSERT)
set(VRC_VERILATOR_ARGS ${VRC_VERILATOR_ARGS} PARENT_SCOPE)

# One library holds every width, so the Verilated runtime (verilated.cpp,
# verilated_fst_c.cpp, ...) is compiled and linked exactly once.
add_library(vrc_sim_models STATIC)
foreach(w ${VRC_RTL_WIDTHS})
  verilate(vrc_sim_models
    SOURCES ${VRC_RTL_SOURCES}
    TOP_MODULE vrc_top
    PREFIX Vvrc_top_b${w}
    TRACE_FST
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS} -GAccWidth=${w})
endforeach()
target_link_libraries(vrc_sim_models PUBLIC Threads::Threads ZLIB::ZLIB)
# Consumers see the Verilated headers as system headers: the project's
# -Werror does not apply to Verilator's own code.
set_target_properties(vrc_sim_models PROPERTIES SYSTEM ON)

# The board: one translation unit a width, and a registry of them.
set(_vrc_board_sources)
set(_vrc_decls "")
set(_vrc_cases "")
set(_vrc_list "")
foreach(w ${VRC_RTL_WIDTHS})
  set(VRC_W ${w})
  configure_file(board_width.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_b${w}.cc @ONLY)
  list(APPEND _vrc_board_sources ${CMAKE_CURRENT_BINARY_DIR}/board_b${w}.cc)
  string(APPEND _vrc_decls "std::unique_ptr<Board> MakeBoardB${w}();\n")
  string(APPEND _vrc_cases "    case ${w}: return MakeBoardB${w}();\n")
  string(APPEND _vrc_list "${w}, ")
endforeach()
set(VRC_BOARD_DECLS "${_vrc_decls}")
set(VRC_BOARD_CASES "${_vrc_cases}")
set(VRC_BOARD_LIST "${_vrc_list}")
configure_file(board_registry.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_registry.cc @ONLY)

add_library(vrc_sim STATIC sram.cc ${_vrc_board_sources}
            ${CMAKE_CURRENT_BINARY_DIR}/board_registry.cc)
target_link_libraries(vrc_sim PUBLIC vrc_sim_models)
vrc_warnings(vrc_sim)
include(board_il.cmake)
