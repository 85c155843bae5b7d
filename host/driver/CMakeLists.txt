# SPDX-License-Identifier: MIT
# The PCI driver (register writes and reads over a bus) and the bus timing
# model. Uses core and the register map generated from rtl/vrc_pkg.sv;
# never sim/.
add_library(vrc_driver STATIC pci_driver.cc imp_driver.cc rc_driver.cc bus_timing.cc)
target_link_libraries(vrc_driver PUBLIC vrc_core vrc_regmap)
vrc_warnings(vrc_driver)
