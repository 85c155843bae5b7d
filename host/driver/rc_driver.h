// SPDX-License-Identifier: MIT
// The ray-casting board's driver (rtl/raycast/vrc_rc_top.sv, docs/BOARD.md
// "--core raycast"): the volume uploaded once into SDRAM in bursts (bricks of
// host/core/volume_layout.h), the table, the occupancy map, the reflectance
// map and the gradient-opacity table when they change, and per frame only the frame's registers that changed, START, one
// read of WAIT and the image in bursts. Everything the board would refuse is
// refused here first, in one line naming the option (UsageError), before
// any word reaches the board.
#ifndef VRC_HOST_DRIVER_RC_DRIVER_H_
#define VRC_HOST_DRIVER_RC_DRIVER_H_

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "host/core/accum_image.h"
#include "host/core/datapath.h"
#include "host/core/map_table.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/core/volume.h"
#include "host/driver/pci_driver.h"
#include "rtl/vrc_rc_pkg.h"

namespace vrc::host {

namespace rc {
inline constexpr uint32_t kCtrl = rtl::kRcRegCtrlAddr;
inline constexpr uint32_t kStatus = rtl::kRcRegStatusAddr;
inline constexpr uint32_t kStart = rtl::kRcRegStartAddr;
inline constexpr uint32_t kStopAt = rtl::kRcRegStopAtAddr;
inline constexpr uint32_t kSize = rtl::kRcRegSizeAddr;
inline constexpr uint32_t kDimX = rtl::kRcRegDimXAddr;
inline constexpr uint32_t kBoxX = rtl::kRcRegBoxXAddr;
inline constexpr uint32_t kUx = rtl::kRcRegUXAddr;
inline constexpr uint32_t kULo = rtl::kRcRegULoAddr;
inline constexpr uint32_t kUpload = rtl::kRcRegUploadAddr;
inline constexpr uint32_t kCycles = rtl::kRcRegCyclesAddr;
inline constexpr uint32_t kSamples = rtl::kRcRegSamplesAddr;
inline constexpr uint32_t kMisses = rtl::kRcRegMissesAddr;
inline constexpr uint32_t kBursts = rtl::kRcRegBurstsAddr;
inline constexpr uint32_t kBeats = rtl::kRcRegBeatsAddr;
inline constexpr uint32_t kWait = rtl::kRcRegWaitAddr;
inline constexpr uint32_t kShade = rtl::kRcRegShadeAddr;
inline constexpr uint32_t kReflZero = rtl::kRcRegReflZeroAddr;
inline constexpr uint32_t kGopacWindow = rtl::kRcGopac;
inline constexpr uint32_t kOccWindow = rtl::kRcOcc;
inline constexpr uint32_t kUploadWindow = rtl::kRcUpload;
inline constexpr uint32_t kSramWindow = rtl::kRcWindow;
inline constexpr uint32_t kImageWindow = rtl::kRcImage;
inline constexpr uint32_t kStatusBusy = 1u << rtl::kRcStatusBusy;
inline constexpr uint32_t kStatusDone = 1u << rtl::kRcStatusDone;
inline constexpr uint32_t kStatusProtoErr = 1u << rtl::kRcStatusProtoErr;
inline constexpr uint32_t kStatusInitDone = 1u << rtl::kRcStatusInitDone;
inline constexpr uint32_t kStatusCacheErr = 1u << rtl::kRcStatusCacheErr;
inline constexpr uint32_t kStatusSdramErr = 1u << rtl::kRcStatusSdramErr;
inline constexpr uint32_t kPixels = rtl::kRcPixels;
inline constexpr uint32_t kPixelsShaded = rtl::kRcPixelsShaded;
inline constexpr uint32_t kPixelsValues = rtl::kRcPixelsValues;
inline constexpr uint32_t kImageWord = rtl::kRcImageWord;
inline constexpr uint32_t kReflWord = rtl::kRcReflWord;
inline constexpr uint32_t kOccWords = rtl::kRcOccWords;
inline constexpr uint32_t kMaxDim = rtl::kRcMaxDim;
inline constexpr int kOccBits = 5;  // OB: 32 blocks an axis
// Words a burst of the bridge moves (the improved board's DMA limit).
inline constexpr uint32_t kBurstWords = 64;
}  // namespace rc

// The registers of one frame (docs/DATAPATH.md "Any view direction"): the
// basis, the image and sample ranges, the volume's dims and the box, the
// rounding, skipping and the stop (StopRule: A >= stop_at ends a ray).
struct RcFrame {
  std::array<int32_t, 9> basis{};  // Ux, Uy, Uz, Vx, .. Dz
  int32_t u_lo = 0, v_lo = 0, k_lo = 0, k_hi = 0;
  uint32_t width = 0, height = 0;
  std::array<uint32_t, 3> dims{}, box_lo{}, box_hi{};  // box_hi inclusive
  bool nearest = false;
  bool skip = false;
  uint32_t stop_at = 0;
  // SHADE and REFL_ZERO (docs/RAYCAST.md "Shading and the modes"): the
  // reflectance map, the gradient-opacity table, the mode, MIP's values,
  // the data's bits r; the reflectance entry of a zero gradient.
  bool reflect = false, gradient_opacity = false;
  RenderMode mode = RenderMode::kComposite;
  bool values = false;
  int data_bits = 16;
  uint16_t refl_zero = 0x8000;
  // The SRAM words the frame writes past the image's first (the image, and
  // MIP's values after it).
  uint32_t ImageWords() const;
  // Every register of the frame as (byte offset, word), in the order written.
  std::vector<std::pair<uint32_t, uint32_t>> Words() const;
};

// Throws UsageError when the volume does not fit the board: more than the
// SDRAM's 2^24 words as bricks (MakeBrickLayout), or an axis above 256 (the
// occupancy map's reach), naming `option`.
void CheckRcVolume(const std::array<uint32_t, 3>& dims, const char* option = "--core raycast");
// What a frame shades or which mode it renders in (RcFrame's fields).
struct RcModes {
  bool reflect = false, gradient_opacity = false;
  RenderMode mode = RenderMode::kComposite;
  bool values = false;
  int data_bits = 16;
  uint16_t refl_zero = 0x8000;
};
// The frame of one view; throws UsageError when its image has more pixels
// than the board's SRAM holds (rc::kPixels; rc::kPixelsShaded with the
// reflectance map, rc::kPixelsValues with MIP's values).
RcFrame MakeRcFrame(const ViewGeometry& geo, const std::array<uint32_t, 3>& dims,
                    const Datapath& dp, bool skip, uint32_t stop_at,
                    const char* option = "--core raycast", const RcModes& modes = {});

class RcDriver {
 public:
  // `drv` (and its device) must outlive this.
  explicit RcDriver(PciDriver& drv) : drv_(drv) {}

  // Reads ID; throws Error unless it is the ray-casting core of `bits`.
  void Probe(int bits);
  // The volume into SDRAM from word 0 as bricks, 4 bus words a burst, in
  // blocks of rc::kBurstWords. Returns the bus words written.
  uint64_t UploadVolume(const Volume& vol);
  // The table through the SRAM window, the occupancy map (rc::kOccWords
  // words) through its window; each only when it differs from what the
  // board holds. Return the words written.
  uint64_t UploadTable(const MapTable& map);
  uint64_t UploadOccupancy(const std::vector<uint16_t>& words);
  // The reflectance map's entries 0 .. 16383 (kDirZero of them; entry 16384
  // is REFL_ZERO, a frame register) into the SRAM at rc::kReflWord, two a
  // word, and the gradient-opacity table (256 words), each only when it
  // differs from what the board holds. Return the words written.
  uint64_t UploadReflectance(const std::vector<uint16_t>& reflect);
  uint64_t UploadGradientOpacity(const std::array<uint8_t, kMagEntries>& fg);
  // The frame's registers that differ from what the board holds.
  void WriteFrame(const RcFrame& f);
  // START, then one read of WAIT. Throws Error (naming the STATUS bits)
  // when the board refused something or its cache or SDRAM saw an error.
  void Run();
  // The image of the frame, read back in bursts.
  AccumImage ReadImage(const RcFrame& f, int bits);
  // MIP / MinIP with f.values: each pixel's m, read back in bursts.
  std::vector<uint16_t> ReadValues(const RcFrame& f);
  // What the board holds is unknown (after a reset).
  void Forget();

  PciDriver& pci() { return drv_; }

 private:
  PciDriver& drv_;
  std::map<uint32_t, uint32_t> held_;   // register words the board holds
  std::vector<uint32_t> table_;         // the table it holds
  std::vector<uint16_t> occ_;           // its occupancy map
  std::vector<uint16_t> reflect_;       // its reflectance map (empty: unknown)
  std::vector<uint8_t> fg_;             // its gradient-opacity table
};

}  // namespace vrc::host

#endif  // VRC_HOST_DRIVER_RC_DRIVER_H_
