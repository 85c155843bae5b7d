# SPDX-License-Identifier: MIT
# Included by tests/CMakeLists.txt: the SystemC board and engine (issue 6).
# A SystemC kernel elaborates once per process: each scenario is its own
# executable (and gtest_discover_tests runs every case in its own process).
vrc_test(systemc_paper_tests SOURCES systemc/paper_board_test.cc
         LIBS vrc_engine_systemc vrc_engine_software vrc_io)
vrc_test(systemc_improved_tests SOURCES systemc/improved_board_test.cc
         LIBS vrc_engine_systemc vrc_engine_software vrc_io)
vrc_test(systemc_tlm_tests SOURCES systemc/board_tlm_test.cc LIBS vrc_sc)
# The engine's PCI device on a recording board: transactions and their times.
vrc_test(systemc_device_tests SOURCES systemc/tlm_device_test.cc LIBS vrc_engine_systemc vrc_sc)
vrc_test(bus_timing_tests SOURCES systemc/bus_timing_test.cc LIBS vrc_driver)
# The improved top verilated with --sc under the ordinary kernel (sc_signals
# and an sc_clock), against the contract: Verilator's SystemC output, which
# the kernel drives through the model's own SC_METHOD.
add_library(vrc_sc_kernel_model STATIC)
verilate(vrc_sc_kernel_model SYSTEMC
  SOURCES ${VRC_IMP_RTL_SOURCES}
  TOP_MODULE vrc_imp_top
  PREFIX Vsc_improved_b12
  VERILATOR_ARGS ${VRC_VERILATOR_ARGS} -GAccWidth=12)
get_target_property(_vrc_kernel_srcs vrc_sc_kernel_model SOURCES)
list(FILTER _vrc_kernel_srcs EXCLUDE REGEX "verilator/include/.*\\.cpp$")
set_property(TARGET vrc_sc_kernel_model PROPERTY SOURCES ${_vrc_kernel_srcs})
target_link_libraries(vrc_sc_kernel_model PUBLIC vrc_sim_models PkgConfig::SYSTEMC)
set_target_properties(vrc_sc_kernel_model PROPERTIES SYSTEM ON)
vrc_test(systemc_kernel_tests SOURCES systemc/kernel_mode_test.cc
         LIBS vrc_sc_kernel_model vrc_sc)
target_compile_definitions(systemc_kernel_tests PRIVATE VM_SC=1)
# Any view direction on both boards (issue 17).
vrc_test(systemc_view_tests SOURCES systemc/view_board_test.cc
         LIBS vrc_engine_systemc vrc_engine_software vrc_io)
# Shading, gradient opacity and MIP / MinIP on both boards (issue 28), and
# the contract's shading anchors on the improved board through its driver.
vrc_test(systemc_shade_tests SOURCES systemc/shade_board_test.cc
         LIBS vrc_engine_systemc vrc_engine_software vrc_io)
vrc_test(systemc_shade_anchor_tests SOURCES systemc/shade_anchor_test.cc
         LIBS vrc_engine_systemc vrc_sc)
# The ray-casting board's timing model (issue 29): samples against host/core,
# hand-computed clocks, pipelines.
vrc_test(systemc_raycast_tests SOURCES systemc/raycast_timing_test.cc
         LIBS vrc_analysis vrc_engine_systemc vrc_engine_software vrc_sc_raycast vrc_sdram vrc_io)
# The board model of the wired core against the Verilated core's clocks.
vrc_test(systemc_raycast_core_tests SOURCES systemc/raycast_core_test.cc
         LIBS vrc_engine_rtl vrc_engine_systemc vrc_engine_software vrc_sc_raycast vrc_sdram vrc_io)
# The ray-casting core's SystemC/TLM board (issue 29): the Verilated core
# against the software engine, its frame's time, its refusals.
vrc_test(systemc_raycast_board_tests SOURCES systemc/raycast_board_test.cc
         LIBS vrc_engine_systemc vrc_engine_software vrc_sc vrc_io)
