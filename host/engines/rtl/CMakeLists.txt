# SPDX-License-Identifier: MIT
# The RTL engines (cores single, interleaved, improved): the PCI driver over
# the Verilated board models of sim/,
# through the hardware render loop (host/engines/hardware/).
add_library(vrc_engine_rtl STATIC rtl_engine.cc rtl_il_engine.cc rtl_imp_engine.cc rtl_rc_engine.cc)
# The models PRIVATE: no header of this library names sim/, so a layer above
# links the models (a static library's dependencies must be) but never sees them.
target_link_libraries(vrc_engine_rtl PUBLIC vrc_engine_api vrc_driver
                      PRIVATE vrc_engine_hardware vrc_sim)
vrc_warnings(vrc_engine_rtl)
