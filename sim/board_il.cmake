# The interleaved core's models and boards (issue 7), one a width of
# VRC_RTL_WIDTHS, into the same libraries as vrc_top's. Included at the end
# of sim/CMakeLists.txt, after vrc_sim_models and vrc_sim exist.
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/il/vrc_il_files.f _vrc_il_files)
set(VRC_RTL_IL_SOURCES ${VRC_RTL_SOURCES})
foreach(f ${_vrc_il_files})
  list(APPEND VRC_RTL_IL_SOURCES ${PROJECT_SOURCE_DIR}/rtl/il/${f})
endforeach()

set(_vrc_il_sources)
set(_vrc_il_decls "")
set(_vrc_il_cases "")
set(_vrc_il_list "")
foreach(w ${VRC_RTL_WIDTHS})
  verilate(vrc_sim_models
    SOURCES ${VRC_RTL_IL_SOURCES}
    TOP_MODULE vrc_top_il
    PREFIX Vvrc_top_il_chk_b${w}
    TRACE_FST
    VERILATOR_ARGS ${VRC_VERILATOR_CHECKED_ARGS} -GAccWidth=${w})
  verilate(vrc_sim_models
    SOURCES ${VRC_RTL_IL_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/tick/vrc_top_il_tick.sv
    TOP_MODULE vrc_top_il_tick
    PREFIX Vvrc_top_il_b${w}
    VERILATOR_ARGS ${VRC_VERILATOR_RENDER_ARGS} -GAccWidth=${w})
  set(VRC_W ${w})
  configure_file(board_il_width.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_il_b${w}.cc @ONLY)
  list(APPEND _vrc_il_sources ${CMAKE_CURRENT_BINARY_DIR}/board_il_b${w}.cc)
  string(APPEND _vrc_il_decls "std::unique_ptr<Board> MakeBoardIlB${w}(ModelFlavour);\n")
  string(APPEND _vrc_il_cases "    case ${w}: return MakeBoardIlB${w}(flavour);\n")
  string(APPEND _vrc_il_list "${w}, ")
endforeach()
set(VRC_BOARD_IL_DECLS "${_vrc_il_decls}")
set(VRC_BOARD_IL_CASES "${_vrc_il_cases}")
set(VRC_BOARD_IL_LIST "${_vrc_il_list}")
configure_file(board_il_registry.cc.in ${CMAKE_CURRENT_BINARY_DIR}/board_il_registry.cc @ONLY)
target_sources(vrc_sim PRIVATE ${_vrc_il_sources}
               ${CMAKE_CURRENT_BINARY_DIR}/board_il_registry.cc)
