# The board wrapper of sim/ over the Verilated top.
vrc_test(sim_board_tests SOURCES board_test.cc LIBS vrc_sim)
