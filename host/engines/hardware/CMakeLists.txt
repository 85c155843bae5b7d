# SPDX-License-Identifier: MIT
# The hardware render loop every hardware engine's cores share, and the 1998
# driver's and the improved board's ways of sending rays: over the PCI driver,
# no model of sim/.
add_library(vrc_engine_hardware STATIC render_loop.cc single_sender.cc improved_sender.cc
            rc_render.cc)
target_link_libraries(vrc_engine_hardware PUBLIC vrc_engine_api vrc_driver
                      PRIVATE vrc_engine_software)  # MIP's reduction of each ray
vrc_warnings(vrc_engine_hardware)
