# SPDX-License-Identifier: MIT
# host/driver: the PCI driver over a device that records what it is asked.
vrc_test(pci_driver_tests SOURCES pci_driver_test.cc LIBS vrc_driver)
