// SPDX-License-Identifier: MIT
// The improved board's driver (rtl/improved/, docs/BOARD.md "The improved
// board"): the table through window A, passes of rays streamed into the
// voxel FIFO, the image read back from window B; and the shading stage and
// MIP modes of issue 28 (docs/REGISTERS.md "Shading"). The word formats are
// free functions too, so that an engine that times its own bursts (the
// SystemC engine) packs the same words and sends them its own way.
#ifndef VRC_HOST_DRIVER_IMP_DRIVER_H_
#define VRC_HOST_DRIVER_IMP_DRIVER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/shade.h"
#include "host/driver/pci_driver.h"
#include "rtl/vrc_pkg.h"

namespace vrc::host {

namespace imp {
inline constexpr uint32_t kStart = rtl::kImpRegStartAddr;          // WO first pixel; starts
inline constexpr uint32_t kRayLen = rtl::kImpRegRayLenAddr;        // RW samples a ray
inline constexpr uint32_t kPixel = rtl::kImpRegPixelAddr;          // RO pixel in progress
inline constexpr uint32_t kVoxel1 = rtl::kImpRegVoxel1Addr;        // WO one plain voxel
inline constexpr uint32_t kShade = rtl::kImpRegShadeAddr;          // RW reflect, gopac bits
inline constexpr uint32_t kMode = rtl::kImpRegModeAddr;            // RW composite, mip, minip
inline constexpr uint32_t kGopac = rtl::kImpRegGopacAddr;          // WO M << 8 | Fg
inline constexpr uint32_t kReflZero = rtl::kImpRegReflZeroAddr;    // RW reflectance entry 16384
inline constexpr uint32_t kFifo = rtl::kImpFifo;                   // two plain voxels a word
inline constexpr uint32_t kFifoShaded = rtl::kImpFifoShaded;       // a shaded sample: two words
inline constexpr uint32_t kWindowA = rtl::kImpWindowA;             // the table, a word an entry
inline constexpr uint32_t kWindowB = rtl::kImpWindowB;             // the image
inline constexpr uint32_t kWindowRefl = rtl::kImpWindowRefl;       // reflectance entries 0..16383
inline constexpr uint32_t kStatusBusy = 1u << rtl::kImpStatusBusy;
inline constexpr uint32_t kReflWords = kDirZero / 2;               // two entries a window word
}  // namespace imp

// The most pixels one START may composite: bank B holds 32K pixels, 28K
// while the reflectance map sits at its top, 16K in MIP/MinIP (eight
// 16-bit words a pixel).
uint32_t ImpPixelsPerPass(RenderMode mode, bool shading);
// Window-B words a pixel of the image: 2 (R << 16 | G, B << 16 | A), 4 in
// MIP/MinIP (the same, then m << 16, then a word not written).
uint32_t ImpImageWordsPerPixel(RenderMode mode);

// The reflectance map's entries 0..16383 as the words of window REFL
// (entry 2k in the high half of word k); entry 16384 goes to kReflZero.
// Throws Error unless `reflect` has kDirEntries entries.
std::vector<uint32_t> ImpReflectanceWords(const std::vector<uint16_t>& reflect);
// IMP_REG_SHADE's value for the tables (reflectance map, gradient opacity).
uint32_t ImpShadeBits(const ShadeTables& t);
uint32_t ImpModeValue(RenderMode mode);

// One shaded sample as its two FIFO words (to kFifoShaded + 8 i, + 8 i + 4
// in a burst): dir << 16 | value, then M. dir is 0..16384, mag 0..255.
inline void PackImpShadedSample(uint16_t value, uint32_t dir, uint32_t mag, uint32_t out[2]) {
  out[0] = (dir & 0x7fffu) << 16 | value;
  out[1] = mag & 0xffu;
}

// One pixel of a read-back image: its accumulators, and m in MIP/MinIP.
struct ImpPixel {
  Accum acc;
  uint16_t m = 0;
};
// Pixel i of `words` (ImpImageWordsPerPixel(mode) words a pixel).
ImpPixel DecodeImpPixel(const uint32_t* words, uint32_t i, RenderMode mode);

// A shaded sample: its value, direction index (0..16384) and magnitude
// index (0..255), as DirectionIndex and MagnitudeIndex give them.
struct ShadedSample {
  uint16_t value = 0;
  uint16_t dir = 0;
  uint8_t mag = 0;
};

// The operations over programmed transfers (PciDevice): each word one
// transfer, the bursts as back-to-back transfers at rising addresses.
class ImpDriver {
 public:
  // `dev` must outlive the driver.
  explicit ImpDriver(PciDevice& dev) : drv_(dev) {}

  PciDriver& pci() { return drv_; }
  // The colour table into bank A (throws Error as PciDriver::UploadTable).
  void UploadTable(const MapTable& map);
  // The reflectance map (when t.shade), the gradient-opacity table (when
  // t.gradient_opacity) and IMP_REG_SHADE. Throws Error on a table of the
  // wrong size or an Fg above 128. Once a shaded render, not once a board:
  // an unshaded pass of more than 28K pixels, or a MIP pass of more than
  // 14K, writes its image over the reflectance map in bank B.
  void UploadShading(const ShadeTables& t);
  void SetMode(RenderMode mode) { drv_.Write(imp::kMode, ImpModeValue(mode)); }
  void SetRounding(Rounding r) { drv_.SetRounding(r); }
  // A pass: rays of `ray_len` samples (>= 1) into pixels first, first + 1, ...
  void StartPass(uint32_t ray_len, uint32_t first_pixel);
  // Plain voxels, two a FIFO word (an odd last one through VOXEL1).
  void SendVoxels(const uint16_t* voxels, size_t n);
  // Shaded samples, two FIFO words each.
  void SendShaded(const ShadedSample* samples, size_t n);
  // Polls STATUS until the board has composited everything it was sent.
  void WaitIdle();
  // Pixels 0 .. n-1 of the pass's image (waits for the board first).
  std::vector<ImpPixel> ReadImage(uint32_t n, RenderMode mode);

 private:
  PciDriver drv_;
};

}  // namespace vrc::host

#endif  // VRC_HOST_DRIVER_IMP_DRIVER_H_
