# SPDX-License-Identifier: MIT
# The SystemC engine: the hardware render loop and the PCI driver over a TLM-2.0
# initiator of the SystemC board model of sim/systemc/ (only it needs SystemC).
add_library(vrc_engine_systemc STATIC systemc_engine.cc systemc_rc_engine.cc tlm_device.cc
            raycast_timing.cc)
target_link_libraries(vrc_engine_systemc PUBLIC vrc_engine_api vrc_driver
                      PRIVATE vrc_engine_hardware vrc_sc vrc_sc_raycast)
vrc_warnings(vrc_engine_systemc)
# Where `make fpga` writes its report by default (RaycastFpgaClock).
target_compile_definitions(vrc_engine_systemc PRIVATE VRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
