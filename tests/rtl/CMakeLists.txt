# SPDX-License-Identifier: MIT
# Each RTL block verilated alone, driven against the C++ contract model.
add_library(vrc_rtl_block_models STATIC)
# verilate_block(PREFIX TOP [params...])
function(vrc_verilate_block prefix top)
  verilate(vrc_rtl_block_models
    SOURCES ${VRC_RTL_SOURCES}
    TOP_MODULE ${top}
    PREFIX ${prefix}
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS} ${ARGN})
endfunction()
foreach(w 8 12 16)
  vrc_verilate_block(Vvrc_datapath_b${w} vrc_datapath -GAccWidth=${w})
endforeach()
foreach(w 8 16)
  vrc_verilate_block(Vvrc_opacity_acc_b${w} vrc_opacity_acc -GAccWidth=${w})
  vrc_verilate_block(Vvrc_color_acc_b${w} vrc_color_acc -GAccWidth=${w})
endforeach()
vrc_verilate_block(Vvrc_voxel_reg vrc_voxel_reg)
vrc_verilate_block(Vvrc_sram_if vrc_sram_if)
vrc_verilate_block(Vvrc_bus_if_b12 vrc_bus_if -GAccWidth=12)
target_link_libraries(vrc_rtl_block_models PUBLIC Threads::Threads ZLIB::ZLIB)
set_target_properties(vrc_rtl_block_models PROPERTIES SYSTEM ON)

vrc_test(rtl_block_tests
  SOURCES datapath_test.cc accumulator_test.cc voxel_reg_test.cc
          sram_if_test.cc bus_if_test.cc
  LIBS vrc_rtl_block_models vrc_core)
# The C++ register map generated from rtl/vrc_pkg.sv, and its generator.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
vrc_test(regmap_tests SOURCES regmap_test.cc LIBS vrc_regmap LABELS rtl)
target_compile_definitions(regmap_tests PRIVATE VRC_PYTHON="${Python3_EXECUTABLE}")

# Lint and synthesis of rtl/ as tests: any warning fails them.
find_program(VRC_VERILATOR verilator)
add_test(NAME rtl_lint
         COMMAND ${CMAKE_COMMAND} -DVERILATOR=${VRC_VERILATOR}
                 -DRTL_DIR=${PROJECT_SOURCE_DIR}/rtl -P ${CMAKE_CURRENT_SOURCE_DIR}/lint.cmake)
set_tests_properties(rtl_lint PROPERTIES LABELS "lint")
find_program(VRC_YOSYS yosys)
add_test(NAME rtl_synth
         COMMAND ${CMAKE_COMMAND} -DYOSYS=${VRC_YOSYS}
                 -DRTL_DIR=${PROJECT_SOURCE_DIR}/rtl -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/synth.cmake)
set_tests_properties(rtl_synth PROPERTIES LABELS "lint")

# The improved core (rtl/improved/) at B = 8, 12, 16: the board of
# sim/board_imp.h (its assertions and fault port), the shading stage and MIP
# modes through the improved board's driver (imp_shade_test.cc); and the
# shading stage's blocks alone.
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/improved/vrc_imp_files.f _vrc_imp_test_files)
set(_vrc_imp_test_sources ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt)
foreach(f ${_vrc_imp_test_files})
  list(APPEND _vrc_imp_test_sources ${PROJECT_SOURCE_DIR}/rtl/${f})
endforeach()
add_library(vrc_rtl_imp_models STATIC)
# The shading stage's blocks alone, for the exhaustive test.
foreach(blk color opacity gtable)
  set(_top vrc_shade_${blk})
  if(blk STREQUAL "gtable")
    set(_top vrc_imp_gtable)
  endif()
  verilate(vrc_rtl_imp_models
    SOURCES ${_vrc_imp_test_sources}
    TOP_MODULE ${_top}
    PREFIX Vshade_${blk}
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS})
endforeach()
# The Verilated runtime once, from vrc_sim_models (the board's).
get_target_property(_vrc_imp_test_srcs vrc_rtl_imp_models SOURCES)
list(FILTER _vrc_imp_test_srcs EXCLUDE REGEX "verilator/include/.*\\.cpp$")
set_property(TARGET vrc_rtl_imp_models PROPERTY SOURCES ${_vrc_imp_test_srcs})
target_link_libraries(vrc_rtl_imp_models PUBLIC vrc_sim_models Threads::Threads ZLIB::ZLIB)
set_target_properties(vrc_rtl_imp_models PROPERTIES SYSTEM ON)
vrc_test(rtl_imp_shade_tests SOURCES imp_shade_test.cc shade_exhaustive_test.cc
  LIBS vrc_rtl_imp_models vrc_sim vrc_driver vrc_core)
