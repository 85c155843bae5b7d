// SPDX-License-Identifier: MIT
#include "host/driver/pci_driver.h"

#include <cstdio>
#include <string>

#include "host/core/error.h"

namespace vrc::host {

int PciDriver::Probe(int expected_bits) {
  const uint32_t id = Read(regs::kId);
  if ((id >> 16) != regs::kIdMagic) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08x", static_cast<unsigned>(id));
    throw Error(std::string("board: ID ") + hex + ": not a vrc coprocessor");
  }
  const int bits = static_cast<int>(id & 0x1f);
  if (expected_bits != 0 && bits != expected_bits) {
    throw Error("board: ID width " + std::to_string(bits) + ": expected " +
                std::to_string(expected_bits));
  }
  return bits;
}

void PciDriver::UploadTable(const MapTable& map) {
  map.Check("map");
  if (map.size() > regs::kSramWords) {
    throw Error("map: entries " + std::to_string(map.size()) +
                ": more than the board's SRAM holds");
  }
  WriteBlock(regs::kSramWindow, map.entries().data(), map.size());
}

std::vector<uint32_t> PciDriver::ReadSram(uint32_t first, uint32_t n) {
  if (first > regs::kSramWords || n > regs::kSramWords - first) {
    throw Error("board: SRAM words " + std::to_string(first) + " + " +
                std::to_string(n) + ": outside the window");
  }
  std::vector<uint32_t> words(n);
  ReadBlock(regs::kSramWindow + 4 * first, words.data(), n);
  return words;
}

}  // namespace vrc::host
