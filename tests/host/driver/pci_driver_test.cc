// SPDX-License-Identifier: MIT
// The PCI driver (host/driver/pci_driver.h) over a device that records each
// call: its blocks are counted as their words, reach the device as one call
// each (a device that bursts sees the whole block) or, by default, as single
// transfers at incrementing offsets; the table upload and the SRAM read-back
// are such blocks.
#include "host/driver/pci_driver.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/map_table.h"

namespace vrc::host {
namespace {

// Single transfers only (PciDevice's default blocks); memory a word an offset.
class SingleDevice : public PciDevice {
 public:
  void Write32(uint32_t offset, uint32_t data) override {
    calls.push_back("w" + std::to_string(offset));
    mem[offset] = data;
  }
  uint32_t Read32(uint32_t offset) override {
    calls.push_back("r" + std::to_string(offset));
    return mem[offset];
  }
  void WriteRepeated16(uint32_t, const uint16_t*, size_t, ptrdiff_t) override {}
  uint64_t cycles() const override { return 0; }
  std::vector<std::string> calls;
  std::map<uint32_t, uint32_t> mem;
};

// A device that moves a block in one call (as a bus master's target would).
class BlockDevice final : public SingleDevice {
 public:
  void WriteBlock32(uint32_t offset, const uint32_t* data, size_t n) override {
    calls.push_back("W" + std::to_string(offset) + "x" + std::to_string(n));
    for (size_t i = 0; i < n; ++i) mem[offset + 4 * static_cast<uint32_t>(i)] = data[i];
  }
  void ReadBlock32(uint32_t offset, uint32_t* data, size_t n) override {
    calls.push_back("R" + std::to_string(offset) + "x" + std::to_string(n));
    for (size_t i = 0; i < n; ++i) data[i] = mem[offset + 4 * static_cast<uint32_t>(i)];
  }
};

TEST(PciDriver, BlocksAreSingleTransfersByDefaultAndCountedAsWords) {
  SingleDevice dev;
  PciDriver drv(dev);
  const uint32_t words[] = {11, 22, 33};
  drv.WriteBlock(0x100, words, 3);
  uint32_t back[3] = {};
  drv.ReadBlock(0x104, back, 2);
  EXPECT_EQ(dev.calls, (std::vector<std::string>{"w256", "w260", "w264", "r260", "r264"}));
  EXPECT_EQ(back[0], 22u);
  EXPECT_EQ(back[1], 33u);
  EXPECT_EQ(drv.bus_writes(), 3u);
  EXPECT_EQ(drv.bus_reads(), 2u);
}

TEST(PciDriver, ADeviceThatBurstsSeesEachBlockWhole) {
  BlockDevice dev;
  PciDriver drv(dev);
  MapTable map(8);
  for (uint32_t i = 0; i < map.size(); ++i) map.set_entry(i, PackEntry(i, 255 - i, i / 2, i % 128));
  drv.UploadTable(map);
  const std::vector<uint32_t> sram = drv.ReadSram(10, 5);
  const std::string window = std::to_string(regs::kSramWindow);
  EXPECT_EQ(dev.calls, (std::vector<std::string>{"W" + window + "x256",
                                                  "R" + std::to_string(regs::kSramWindow + 40) +
                                                      "x5"}));
  for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(sram[i], map.entry(10 + i)) << i;
  EXPECT_EQ(drv.bus_writes(), 256u);
  EXPECT_EQ(drv.bus_reads(), 5u);
  EXPECT_THROW(drv.ReadSram(regs::kSramWords - 2, 3), Error);
  EXPECT_EQ(drv.bus_reads(), 5u) << "a refused read-back reads nothing";
}

}  // namespace
}  // namespace vrc::host
