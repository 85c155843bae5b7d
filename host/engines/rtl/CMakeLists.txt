# SPDX-License-Identifier: MIT
# The RTL engines: the PCI driver over the Verilated board models of sim/.
add_library(vrc_engine_rtl STATIC render_loop.cc rtl_engine.cc rtl_il_engine.cc)
# The models PRIVATE: no header of this library names sim/, so a layer above
# links the models (a static library's dependencies must be) but never sees them.
target_link_libraries(vrc_engine_rtl PUBLIC vrc_engine_api vrc_driver PRIVATE vrc_sim
                      vrc_engine_software)  # MIP's reduction of each ray
vrc_warnings(vrc_engine_rtl)
