# SPDX-License-Identifier: MIT
# The ray-casting core's blocks (rtl/raycast/), each verilated alone.
include(${CMAKE_CURRENT_SOURCE_DIR}/cache.cmake)
# The ray-casting core's arithmetic front end (rtl/raycast/vrc_rc_front.f,
# docs/RAYCAST.md), each block Verilated alone and driven against the
# host/core functions the software engine renders with.
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_front.f _vrc_rc_front_lines)
set(VRC_RC_FRONT_SOURCES ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt)
foreach(line ${_vrc_rc_front_lines})
  if(line MATCHES "^raycast/")
    list(APPEND VRC_RC_FRONT_SOURCES ${PROJECT_SOURCE_DIR}/rtl/${line})
  endif()
endforeach()

add_library(vrc_rc_front_models STATIC)
function(vrc_rc_verilate prefix top)
  verilate(vrc_rc_front_models
    SOURCES ${VRC_RC_FRONT_SOURCES}
    TOP_MODULE ${top}
    PREFIX ${prefix}
    VERILATOR_ARGS ${VRC_VERILATOR_ARGS} ${ARGN})
endfunction()
vrc_rc_verilate(Vrc_raygen vrc_rc_raygen)
vrc_rc_verilate(Vrc_interp16 vrc_rc_interp -GVoxWidth=16 -GTagWidth=8)
vrc_rc_verilate(Vrc_cdiff16 vrc_rc_cdiff -GVoxWidth=16)
vrc_rc_verilate(Vrc_gradient16 vrc_rc_gradient -GVoxWidth=16 -GTagWidth=8)
target_link_libraries(vrc_rc_front_models PUBLIC Threads::Threads ZLIB::ZLIB)
set_target_properties(vrc_rc_front_models PROPERTIES SYSTEM ON)

vrc_test(raycast_front_tests
  SOURCES raygen_test.cc interp_test.cc gradient_test.cc
  LIBS vrc_rc_front_models vrc_core
  LABELS rtl)

# Lint (Verilator -Wall, every block as its top) and Yosys synthesis of the
# front end: any message fails.
add_test(NAME raycast_front_lint
         COMMAND ${CMAKE_COMMAND} -DVERILATOR=${VRC_VERILATOR} -DRTL_DIR=${PROJECT_SOURCE_DIR}/rtl
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/front_lint.cmake)
add_test(NAME raycast_front_synth
         COMMAND ${CMAKE_COMMAND} -DYOSYS=${VRC_YOSYS} -DRTL_DIR=${PROJECT_SOURCE_DIR}/rtl
                 -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/front_synth.cmake)
set_tests_properties(raycast_front_lint raycast_front_synth PROPERTIES LABELS "lint")

# Icarus cross-simulation of the front end against the contract written in
# SystemVerilog (tests/cross_sim/vrc_rc_front_tb.sv); make mutate runs it too.
add_test(NAME raycast_front_xsim
         COMMAND bash -c "set -e; cd ${CMAKE_CURRENT_BINARY_DIR}; \
iverilog -g2012 -s vrc_rc_front_tb -o rc_front.vvp \
$(sed -n 's|^raycast/|${PROJECT_SOURCE_DIR}/rtl/raycast/|p' ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_front.f) \
${PROJECT_SOURCE_DIR}/tests/cross_sim/vrc_rc_front_tb.sv; \
vvp -n rc_front.vvp | tee rc_front.log; grep -q 'rc front agrees' rc_front.log; \
! grep -q MISMATCH rc_front.log")
set_tests_properties(raycast_front_xsim PROPERTIES LABELS "rtl" TIMEOUT 300)
set_tests_properties(raycast_front_lint raycast_front_synth PROPERTIES TIMEOUT 600)

# One pipeline of the ray-casting core for the iCE40 (rtl/fpga/vrc_rc_fpga_pipe.sv,
# docs/FPGA.md "The ray-casting pipeline"): Verilator -Wall at B = 8, 12, 16,
# and Yosys synth_ice40 + nextpnr --pack-only for the UP5K at B = 12 (its
# blocks all there, its DSP/RAM/SPRAM budget kept, no latch or warning;
# about 2 minutes, so label slow). Placement and Fmax: make fpga-raycast.
add_test(NAME raycast_fpga_lint
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/fpga/raycast_synth.sh lint
                 ${PROJECT_SOURCE_DIR} ${VRC_VERILATOR})
set_tests_properties(raycast_fpga_lint PROPERTIES LABELS "lint" TIMEOUT 300)
add_test(NAME FpgaSynth.RaycastPipelineUp5kB12FitsItsBudgetsNoLatches
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/fpga/raycast_synth.sh synth
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fpga_raycast)
set_tests_properties(FpgaSynth.RaycastPipelineUp5kB12FitsItsBudgetsNoLatches
                     PROPERTIES LABELS "fpga;slow" TIMEOUT 900)
