# Included by tests/CMakeLists.txt: the SystemC board and engine (issue 6).
# A SystemC kernel elaborates once per process: each scenario is its own
# executable (and gtest_discover_tests runs every case in its own process).
vrc_test(systemc_paper_tests SOURCES systemc/paper_board_test.cc
         LIBS vrc_host_systemc)
vrc_test(systemc_improved_tests SOURCES systemc/improved_board_test.cc
         LIBS vrc_host_systemc)
vrc_test(systemc_tlm_tests SOURCES systemc/board_tlm_test.cc LIBS vrc_sc)
vrc_test(bus_timing_tests SOURCES systemc/bus_timing_test.cc LIBS vrc_host)
# The same Verilated SystemC model under the ordinary kernel (sc_signals and
# an sc_clock), against the contract.
vrc_test(systemc_kernel_tests SOURCES systemc/kernel_mode_test.cc LIBS vrc_sc_models vrc_sc)
target_compile_definitions(systemc_kernel_tests PRIVATE VM_SC=1)
