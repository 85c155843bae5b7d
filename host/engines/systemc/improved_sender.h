// SPDX-License-Identifier: MIT
// How the improved board's driver sends rays (docs/BOARD.md "--core
// improved"), through the one PCI driver. The rays go in passes; a pass is
// START, the samples of its rays, ray after ray, then the pass's image read
// back from bank B in one block. A plain sample is half a word, two a word
// (the first in bits 15:0) in bursts of up to 64 words to the FIFO (an odd
// last sample alone to VOXEL1); a shaded one (--shade, --gradient-opacity)
// two words to FIFO_SHADED, its value with the direction index the host
// took from the contract's gradient, then its magnitude index
// (PackImpShadedSample; docs/REGISTERS.md "Shading"). The image is two words
// a pixel, four in MIP / MinIP (the ray's m beside its accumulators). A pass
// holds rays of one length (RAY_LEN) and at most the pixels bank B has room
// for (ImpPixelsPerPass: 32K, 28K beside the reflectance map, 16K in MIP):
// along an axis whole rows, at any view direction runs of consecutive
// pixels with as many samples (a pixel without a sample ends a run).
//
// Time, the host beside the DMA (host/driver/bus_timing.h): before each
// burst the host gathers the samples it carries (strided_voxel_s each for
// rays along y or z and for resampled view rays, nothing along x, where the
// DMA reads them in place: a shaded sample's indices, like the voxel, are
// taken to lie in memory, computed once a volume as GradientVolume does)
// and sets the burst up (burst_overhead_s); a burst starts when its data is
// ready and the bus is free. Along an axis the host fills the next buffer
// while the DMA sends the last, and gathers an odd last sample with the last
// burst; a view's host waits for each burst to end before it fills the next.
#ifndef VRC_HOST_ENGINES_SYSTEMC_IMPROVED_SENDER_H_
#define VRC_HOST_ENGINES_SYSTEMC_IMPROVED_SENDER_H_

#include <cstdint>
#include <utility>
#include <vector>

#include <systemc>

#include "host/driver/imp_driver.h"
#include "host/driver/pci_driver.h"
#include "host/engines/hardware/render_loop.h"
#include "host/engines/systemc/tlm_device.h"

namespace vrc::host {

// What the improved board holds between renders besides its colour table:
// the shading tables and the registers its stage reads. A reset clears it
// (the registers reset, REFL_ZERO with them).
struct ImpHeld {
  std::vector<uint16_t> reflect;  // the reflectance map in bank B (empty: not there)
  std::vector<uint8_t> fg;        // the gradient-opacity table (empty: not loaded)
  uint32_t shade = 0, mode = 0;   // SHADE, MODE
};

// Puts on the board what `job` needs and `held` says it lacks: the
// reflectance map (DMA bursts into WINDOW_REFL, entry 16384 to REFL_ZERO)
// and the gradient-opacity table (GOPAC, one write an entry) of job.shade,
// SHADE and MODE; updates `held`.
void LoadImpStage(PciDriver& drv, const RowJob& job, ImpHeld* held);

class ImprovedSender final : public RowSender {
 public:
  // `dev` is the device behind `drv`, for the host's time. `held`: a pass
  // whose image reaches the reflectance map's words forgets the map there.
  ImprovedSender(const RowJob& job, PciDriver& drv, TlmDevice& dev, ImpHeld* held);

  uint64_t SendRow(uint32_t v) override;
  void Finish() override { EndPass(); }

 private:
  // Pixel (u, v)'s ray: `n` plain samples from `ray`, `step` apart.
  void SendRay(uint32_t u, uint32_t v, const uint16_t* ray, uint32_t n, int64_t step);
  // Pixel (u, v)'s ray of shaded samples.
  void SendShadedRay(uint32_t u, uint32_t v, const ShadedSample* ray, uint32_t n);
  // Ends the pass unless a ray of `n` samples can join it.
  void Room(uint32_t n);
  // RAY_LEN (when it changes; at every pass of a view), START.
  void StartPass(uint32_t len);
  // One plain sample into the burst buffer; a full buffer goes out.
  void Push(uint16_t sample);
  // One shaded sample, its two words.
  void PushShaded(const ShadedSample& s);
  // The buffer's whole words to the FIFO, one burst, when the data is ready.
  void Burst();
  // The last burst, the odd sample, the image read back into job.out (and
  // each ray's m into job.values).
  void EndPass();

  const RowJob& j_;
  PciDriver& drv_;
  TlmDevice& dev_;
  ImpHeld* held_;
  const bool axis_;    // rays along an axis (else resampled view rays)
  const bool shaded_;  // two words a sample to FIFO_SHADED
  const uint32_t max_words_, max_pixels_;
  const sc_core::sc_time gather_, burst_host_, write_host_;

  // The pass: its pixels in order, their ray length, the burst buffer.
  std::vector<std::pair<uint32_t, uint32_t>> pixels_;
  uint32_t len_ = 0;  // RAY_LEN on the board (0: not written yet)
  std::vector<uint32_t> buf_;
  uint32_t words_ = 0;  // whole words in buf_
  bool half_ = false;   // buf_[words_] holds a first sample
  // The host's time: its data ready for the last burst, that burst's start.
  sc_core::sc_time host_, last_burst_;
  std::vector<uint16_t> samples_;       // a view's resampled ray
  std::vector<ShadedSample> shaded_ray_;  // a shaded ray's samples
};

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_SYSTEMC_IMPROVED_SENDER_H_
