// SPDX-License-Identifier: MIT
// The PCI driver of the coprocessor board: 32-bit memory reads and writes
// into the board's BAR (the register map of docs/REGISTERS.md), counted, and
// the operations a renderer needs built from them. It sees the board only
// through PciDevice, so nothing here knows whether the board is real or
// simulated.
#ifndef VRC_HOST_DRIVER_PCI_DRIVER_H_
#define VRC_HOST_DRIVER_PCI_DRIVER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/map_table.h"
#include "rtl/vrc_pkg.h"

namespace vrc::host {

// Byte offsets in the board's BAR (docs/REGISTERS.md).
namespace regs {
// Byte offsets and bits of rtl/vrc_pkg.sv, through the header generated from it.
inline constexpr uint32_t kId = rtl::kRegIdAddr;                // RO magic, version, B
inline constexpr uint32_t kCtrl = rtl::kRegCtrlAddr;            // RW bit 0: rounding nearest
inline constexpr uint32_t kStatus = rtl::kRegStatusAddr;        // RO pending, sat, opaque, win
inline constexpr uint32_t kClear = rtl::kRegClearAddr;          // WO any value: clear
inline constexpr uint32_t kVoxel = rtl::kRegVoxelAddr;          // WO bits 15:0: one sample
inline constexpr uint32_t kAccPacked = rtl::kRegAccPackedAddr;  // RO top 8 bits of A, R, G, B
inline constexpr uint32_t kAccRG = rtl::kRegAccRgAddr;          // RO Cr << 16 | Cg
inline constexpr uint32_t kAccBA = rtl::kRegAccBaAddr;          // RO Cb << 16 | A
inline constexpr uint32_t kSamples = rtl::kRegSamplesAddr;      // RO samples since clear
inline constexpr uint32_t kSramWindow = rtl::kSramWindow;       // 128K words of SRAM
inline constexpr uint32_t kSramWords = 1u << 17;

inline constexpr uint32_t kIdMagic = rtl::kIdMagic;  // ID bits 31:16, "VR"
inline constexpr uint32_t kStatusPending = 1u << rtl::kStatusPending;
inline constexpr uint32_t kStatusSaturated = 1u << rtl::kStatusSaturated;
inline constexpr uint32_t kStatusOpaque = 1u << rtl::kStatusOpaque;
inline constexpr uint32_t kStatusWindowBusy = 1u << rtl::kStatusWinBusy;
}  // namespace regs

// A target on the PCI bus: 32-bit memory transactions at byte offsets of its
// BAR. A block (WriteBlock32, ReadBlock32) is n words at incrementing
// offsets: a device that models the bus may move it as bursts (the improved
// board's DMA); by default, and on a board that takes only programmed I/O,
// it is n single transactions. Either way it is n words on the bus.
class PciDevice {
 public:
  virtual ~PciDevice() = default;
  virtual void Write32(uint32_t offset, uint32_t data) = 0;
  virtual uint32_t Read32(uint32_t offset) = 0;
  // n single writes of data[i * stride] to one offset, back to back (the
  // voxels of a ray into the voxel register).
  virtual void WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                               ptrdiff_t stride) = 0;
  // data[i] to offset + 4 i for i in 0 .. n-1 (the table into the SRAM
  // window; the improved board's voxels into its FIFO window, whose every
  // offset is the FIFO).
  virtual void WriteBlock32(uint32_t offset, const uint32_t* data, size_t n) {
    for (size_t i = 0; i < n; ++i) Write32(offset + 4 * static_cast<uint32_t>(i), data[i]);
  }
  // data[i] from offset + 4 i for i in 0 .. n-1 (SRAM through the window;
  // the improved board's image from bank B).
  virtual void ReadBlock32(uint32_t offset, uint32_t* data, size_t n) {
    for (size_t i = 0; i < n; ++i) data[i] = Read32(offset + 4 * static_cast<uint32_t>(i));
  }
  // The board's clock cycles so far.
  virtual uint64_t cycles() const = 0;
};

class PciDriver {
 public:
  // `dev` must outlive the driver.
  explicit PciDriver(PciDevice& dev) : dev_(dev) {}

  uint32_t Read(uint32_t offset) {
    ++reads_;
    return dev_.Read32(offset);
  }
  void Write(uint32_t offset, uint32_t data) {
    ++writes_;
    dev_.Write32(offset, data);
  }

  // Reads ID; throws Error when its magic is wrong or its width is not
  // `expected_bits` (0: any). Returns B.
  int Probe(int expected_bits = 0);
  void SetRounding(Rounding r) {
    Write(regs::kCtrl, r == Rounding::kNearest ? 1u : 0u);
  }
  void Clear() { Write(regs::kClear, 0); }
  void WriteVoxel(uint16_t v) { Write(regs::kVoxel, v); }
  // One write a voxel, voxels[i * stride] for i in 0 .. n-1.
  void WriteVoxels(const uint16_t* voxels, size_t n, ptrdiff_t stride) {
    writes_ += n;
    dev_.WriteRepeated16(regs::kVoxel, voxels, n, stride);
  }
  // The four accumulators at full width: two reads.
  Accum ReadAccum() {
    const uint32_t rg = Read(regs::kAccRG);
    const uint32_t ba = Read(regs::kAccBA);
    return Accum{rg >> 16, rg & 0xffff, ba >> 16, ba & 0xffff};
  }
  // Their top 8 bits as one word, a << 24 | R << 16 | G << 8 | B: one read.
  uint32_t ReadAccumPacked() { return Read(regs::kAccPacked); }
  uint32_t ReadStatus() { return Read(regs::kStatus); }
  uint32_t ReadSampleCount() { return Read(regs::kSamples); }

  // n words to offset + 4 i (PciDevice::WriteBlock32), counted as n writes.
  void WriteBlock(uint32_t offset, const uint32_t* data, size_t n) {
    writes_ += n;
    dev_.WriteBlock32(offset, data, n);
  }
  // n words from offset + 4 i (PciDevice::ReadBlock32), counted as n reads.
  void ReadBlock(uint32_t offset, uint32_t* data, size_t n) {
    reads_ += n;
    dev_.ReadBlock32(offset, data, n);
  }

  // Writes the table's entries into SRAM words 0 .. size-1 through the
  // window, one block (throws Error if the table does not fit or fails its
  // check).
  void UploadTable(const MapTable& map);
  // Reads SRAM words first .. first+n-1 back through the window.
  std::vector<uint32_t> ReadSram(uint32_t first, uint32_t n);

  uint64_t bus_writes() const { return writes_; }
  uint64_t bus_reads() const { return reads_; }
  uint64_t cycles() const { return dev_.cycles(); }

 private:
  PciDevice& dev_;
  uint64_t writes_ = 0, reads_ = 0;
};

}  // namespace vrc::host

#endif  // VRC_HOST_DRIVER_PCI_DRIVER_H_
