# SPDX-License-Identifier: MIT
# Cross-simulation under Icarus Verilog (issue 4): the contract model writes
# the vectors, scripts/cross_sim.sh replays them; `make cross-sim` runs every
# width, CTest a quick seeded run of B = 8, 12, 16, of both cores (the
# interleaved one with gen_vectors --slots 16).
# Only the header-only contract model and the atomic save: no link against
# vrc_host, whose RTL engine would pull every Verilated model into the build.
add_executable(gen_vectors gen_vectors.cc ${PROJECT_SOURCE_DIR}/host/core/atomic_file.cc)
vrc_warnings(gen_vectors)
add_test(NAME verif_cross_sim
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/cross_sim.sh --quick
                 $<TARGET_FILE:gen_vectors> ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(verif_cross_sim PROPERTIES LABELS verif TIMEOUT 600)
# Line, branch and toggle coverage of every module under rtl/, per file,
# through the four harnesses of scripts/coverage.sh (fails below 95 % line
# or branch, 90 % toggle in any file, or on a cover point never hit); `make
# coverage` is the same script. Slow (eleven Verilated models, some 15
# minutes), so labelled `slow`, which `make test` leaves out; what it runs
# instead is verif_coverage_threshold, the summariser against synthetic
# coverage files above and below the bars (it must fail below them).
add_test(NAME verif_coverage
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/coverage.sh ${CMAKE_BINARY_DIR})
set_tests_properties(verif_coverage PROPERTIES LABELS "verif;slow" TIMEOUT 3600)
add_test(NAME verif_coverage_threshold
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/coverage_report_test.py
                 ${PROJECT_SOURCE_DIR}/scripts/coverage_report.py)
set_tests_properties(verif_coverage_threshold PROPERTIES LABELS verif TIMEOUT 120)
# Mutation testing (issue 19): `make mutate` applies every mutant of
# scripts/mutate.py; CTest runs one end to end (a scratch copy of the tree,
# the mutation, the anchor testbench that kills it, the report), so the
# machinery is known to work. It fails if the mutant survives or its pattern
# no longer matches.
add_test(NAME verif_mutate_one
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/mutate.py
                 --only opacity_round_dropped,model_half_doubled
                 --out ${CMAKE_CURRENT_BINARY_DIR}/mutate_one --gen $<TARGET_FILE:gen_vectors>)
set_tests_properties(verif_mutate_one PROPERTIES LABELS verif TIMEOUT 300)
# The whole ray-casting core under Icarus against Verilator (issue 29 item
# 6): rc_xsim_record renders one frame of a 16^3 volume at an oblique view
# on the Verilated board (B = 12, SDRAM chip model and checker) and writes
# its bus accesses; tests/cross_sim/vrc_rc_top_tb.sv replays them into
# vrc_rc_top under Icarus with behavioural SDRAM and SRAM models and
# compares every read (the image words among them) and the clock count.
# Some 64,300 clocks (the SDRAM's 100 us power-up is 13,358 of them), some
# 15 s of Icarus, so `slow`: `make cross-sim` runs it.
if(12 IN_LIST VRC_RC_WIDTHS)
  add_executable(rc_xsim_record rc_xsim_record.cc)
  target_link_libraries(rc_xsim_record PRIVATE vrc_driver vrc_engine_api vrc_sim)
  vrc_warnings(rc_xsim_record)
  add_test(NAME verif_rc_cross_sim
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/rc_cross_sim.sh
                   $<TARGET_FILE:rc_xsim_record> ${CMAKE_CURRENT_BINARY_DIR}/rc_xsim)
  set_tests_properties(verif_rc_cross_sim PROPERTIES LABELS "verif;slow" TIMEOUT 2400)
endif()
# The ray-casting pipeline's FPGA build simulated (issue 29 items 5-6):
# rc_fpga_sim drives vrc_rc_fpga_cov_top (vrc_rc_fpga_up5k at Part 0, 1, 2
# with the iCE40 primitives' stand-ins, tests/cross_sim/vrc_ice40_sim.sv) by
# its oscillator clock, SPI frames and the SDRAM chip model, and checks every
# pixel, counter and signature against host/core (rc_fpga_main.cc). make
# coverage's rc_fpga harness is the same program with coverage.
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/vrc_files.f _vrc_rc_fpga_core)
set(_vrc_rc_fpga_sources ${CMAKE_CURRENT_SOURCE_DIR}/vrc_rc_fpga_cov.vlt
    ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt ${PROJECT_SOURCE_DIR}/rtl/fpga/vrc_rc_fpga.vlt)
foreach(f ${_vrc_rc_fpga_core} raycast/vrc_rc_raygen.sv raycast/vrc_rc_lerp.sv
          raycast/vrc_rc_interp.sv raycast/vrc_rc_cache_ram.sv raycast/vrc_rc_cache_occ.sv
          raycast/vrc_rc_cache.sv raycast/vrc_rc_sdram.sv raycast/vrc_rc_sdram_check.sv
          fpga/vrc_fpga_spi.sv fpga/vrc_rc_fpga_table.sv fpga/vrc_rc_fpga_pipe.sv
          fpga/vrc_rc_fpga_up5k.sv)
  list(APPEND _vrc_rc_fpga_sources ${PROJECT_SOURCE_DIR}/rtl/${f})
endforeach()
list(APPEND _vrc_rc_fpga_sources ${CMAKE_CURRENT_SOURCE_DIR}/vrc_ice40_sim.sv
     ${CMAKE_CURRENT_SOURCE_DIR}/vrc_rc_fpga_cov_top.sv)
add_library(vrc_rc_fpga_model STATIC)
verilate(vrc_rc_fpga_model SOURCES ${_vrc_rc_fpga_sources} TOP_MODULE vrc_rc_fpga_cov_top
         PREFIX Vrc_fpga_cov VERILATOR_ARGS ${VRC_VERILATOR_ARGS})
target_link_libraries(vrc_rc_fpga_model PUBLIC Threads::Threads)
set_target_properties(vrc_rc_fpga_model PROPERTIES SYSTEM ON)
add_executable(rc_fpga_sim rc_fpga_main.cc)
target_link_libraries(rc_fpga_sim PRIVATE vrc_rc_fpga_model vrc_core vrc_sdram)
vrc_warnings(rc_fpga_sim)
add_test(NAME verif_rc_fpga COMMAND rc_fpga_sim)
set_tests_properties(verif_rc_fpga PROPERTIES LABELS rtl TIMEOUT 300)
# The raycast coverage harness's second half (scripts/coverage.sh, after
# the sweep): the registers and refusals, the fault block on every bit, the
# largest images, on the coverage model (so only with VRC_COVERAGE_WIDTHS
# holding a ray-casting width). Built by the coverage script, not by `make`.
if(12 IN_LIST VRC_RC_WIDTHS)
  add_executable(rc_cov_harness EXCLUDE_FROM_ALL coverage_rc_main.cc coverage_rc_frames.cc)
  target_link_libraries(rc_cov_harness PRIVATE vrc_engine_hardware vrc_driver vrc_engine_api
                        vrc_sim)
  vrc_warnings(rc_cov_harness)
endif()
