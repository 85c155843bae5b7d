# SPDX-License-Identifier: MIT
# The board wrapper of sim/ over the Verilated top.
vrc_test(sim_board_tests SOURCES board_test.cc LIBS vrc_sim)
# The contract's anchors (docs/DATAPATH.md, literal numbers) through the bus of
# both cores' boards (issue 19).
vrc_test(sim_board_anchor_tests SOURCES board_anchor_test.cc LIBS vrc_sim)
# vrc names no Verilator-generated internal (issue 12): the check, and that it bites.
add_test(NAME Lint.VerilatorPublicApiOnly
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/public_api_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/public_api)
set_tests_properties(Lint.VerilatorPublicApiOnly PROPERTIES LABELS "lint")
# make compat refuses a VERILATOR_ROOT without a Verilator, or an older one.
add_test(NAME Compat.RefusesMissingOrOldVerilator
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compat_refuses_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/compat_refuses)
set_tests_properties(Compat.RefusesMissingOrOldVerilator PROPERTIES LABELS "lint")
# The build's Verilator guard: a stale list of Verilated sources stops the
# build before it is compiled (docs/VERILATOR.md, "A list that changed").
add_test(NAME Build.VerilatorGuardStopsAStaleList
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verilator_guard_test.sh
                 ${CMAKE_BINARY_DIR}/vrc_verilator_guard.sh ${CMAKE_CURRENT_BINARY_DIR}/verilator_guard)
set_tests_properties(Build.VerilatorGuardStopsAStaleList PROPERTIES LABELS "lint")
