# SPDX-License-Identifier: MIT
# The board SDRAM (issue 29): the chip model's checker driven directly, and
# the controller (rtl/raycast/vrc_rc_sdram.sv) against the chip model.
# Included from tests/CMakeLists.txt; every case takes seconds.
add_library(vrc_rc_sdram_models STATIC)
# The controller and its protocol checker (VRC_ASSERT instantiates it, so it
# checks the pins in every test).
set(_vrc_rc_sdram_rtl ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_sdram_check.sv
                      ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_sdram.sv)
# 133 MHz, CAS latency 2 (the -7E part's rating), and 143 MHz at CL 3.
verilate(vrc_rc_sdram_models
  SOURCES ${_vrc_rc_sdram_rtl}
  TOP_MODULE vrc_rc_sdram
  PREFIX Vvrc_rc_sdram
  VERILATOR_ARGS ${VRC_VERILATOR_ARGS})
verilate(vrc_rc_sdram_models
  SOURCES ${_vrc_rc_sdram_rtl}
  TOP_MODULE vrc_rc_sdram
  PREFIX Vvrc_rc_sdram_cl3
  VERILATOR_ARGS ${VRC_VERILATOR_ARGS} -GClkPeriodPs=7000 -GCasLatency=3)
target_link_libraries(vrc_rc_sdram_models PUBLIC Threads::Threads ZLIB::ZLIB)
set_target_properties(vrc_rc_sdram_models PROPERTIES SYSTEM ON)

vrc_test(rc_sdram_tests
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_chip_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_ctrl_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_ctrl_cl3_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_model_test.cc
  LIBS vrc_rc_sdram_models vrc_sdram)
# Lint (Verilator -Wall) and synthesis (Yosys) of the controller alone.
add_test(NAME rc_sdram_lint
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_lint.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/rc_sdram_lint)
set_tests_properties(rc_sdram_lint PROPERTIES LABELS "lint" TIMEOUT 300)
# The controller under Icarus, replaying the Verilated run's every clock.
add_executable(rc_sdram_vectors ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_vectors.cc)
target_link_libraries(rc_sdram_vectors PRIVATE vrc_rc_sdram_models vrc_sdram GTest::gtest)
vrc_warnings(rc_sdram_vectors)
add_test(NAME rc_sdram_cross_sim
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_cross_sim.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:rc_sdram_vectors> ${CMAKE_CURRENT_BINARY_DIR}/rc_sdram_xsim)
set_tests_properties(rc_sdram_cross_sim PROPERTIES LABELS "verif" TIMEOUT 300)
# The RTL protocol checker (rtl/raycast/vrc_rc_sdram_check.sv) under Icarus:
# every rule fires alone, then the controller under random requests with only
# that checker on its pins (about 5 s of CPU).
add_test(NAME rc_sdram_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram_check.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/rc_sdram_check)
set_tests_properties(rc_sdram_check PROPERTIES LABELS "verif" TIMEOUT 300)
