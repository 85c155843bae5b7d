# Included by tests/CMakeLists.txt. The SystemC board and engine (issue 6). A SystemC kernel elaborates once per
# process: each scenario is its own executable (and gtest_discover_tests runs
# every case in a process of its own).
vrc_test(systemc_paper_tests SOURCES systemc/paper_board_test.cc
         LIBS vrc_host_systemc)
vrc_test(systemc_improved_tests SOURCES systemc/improved_board_test.cc
         LIBS vrc_host_systemc)
vrc_test(systemc_tlm_tests SOURCES systemc/board_tlm_test.cc LIBS vrc_sc)
vrc_test(bus_timing_tests SOURCES systemc/bus_timing_test.cc LIBS vrc_host)
