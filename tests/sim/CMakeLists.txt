# The board wrapper of sim/ over the Verilated top.
vrc_test(sim_board_tests SOURCES board_test.cc LIBS vrc_sim)
# The contract's anchors (DATAPATH.md, literal numbers) through the bus of
# both cores' boards (issue 19).
vrc_test(sim_board_anchor_tests SOURCES board_anchor_test.cc LIBS vrc_sim)
