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
// Time: a board that models it (the systemc engine's) gives the sender an
// ImpHostTime, which the sender tells when each pass starts and each burst
// goes; the rtl engine's Verilated board counts clocks only, and gives none.
#ifndef VRC_HOST_ENGINES_HARDWARE_IMPROVED_SENDER_H_
#define VRC_HOST_ENGINES_HARDWARE_IMPROVED_SENDER_H_

#include <cstdint>
#include <utility>
#include <vector>

#include "host/driver/imp_driver.h"
#include "host/driver/pci_driver.h"
#include "host/engines/hardware/render_loop.h"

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

// The host's time beside the DMA, kept by a board that models time
// (host/engines/systemc/): told what the sender does when it does it.
class ImpHostTime {
 public:
  virtual ~ImpHostTime() = default;
  // A pass has started (START written).
  virtual void PassStarted() = 0;
  // A burst carrying `gathered` samples the host gathered is about to go.
  virtual void BeforeBurst(uint32_t gathered) = 0;
  // The pass's odd last sample is about to go alone, to VOXEL1.
  virtual void BeforeTail() = 0;
};

// Pixel (u, v)'s shaded samples as the sender sends them (job.shade and
// job.grad set): each value with the direction and magnitude indices of its
// gradient (the voxel's along an axis, the interpolated one at a view).
void ImpShadedRay(const RowJob& job, uint32_t u, uint32_t v, std::vector<ShadedSample>* out);

class ImprovedSender final : public RowSender {
 public:
  // Bursts of at most `max_burst_words` words (the bridge's limit, even
  // for a shaded sample's two). `time`: the host's time, or null. `held`:
  // a pass whose image reaches the reflectance map's words forgets the map
  // there. With job.fault, fills job.report from the samples it sends
  // (counted over the render, as the board counts them).
  ImprovedSender(const RowJob& job, PciDriver& drv, ImpHeld* held, uint32_t max_burst_words,
                 ImpHostTime* time = nullptr);

  uint64_t SendRow(uint32_t v) override;
  void Finish() override { EndPass(); }

 private:
  // A fault's sample: sample i of pixel (u, v)'s ray, the next one sent.
  void Count(uint32_t u, uint32_t v, uint32_t i);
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
  ImpHeld* held_;
  ImpHostTime* time_;
  const bool axis_;    // rays along an axis (else resampled view rays)
  const bool shaded_;  // two words a sample to FIFO_SHADED
  const uint32_t max_words_, max_pixels_;

  // The pass: its pixels in order, their ray length, the burst buffer.
  std::vector<std::pair<uint32_t, uint32_t>> pixels_;
  uint32_t len_ = 0;  // RAY_LEN on the board (0: not written yet)
  std::vector<uint32_t> buf_;
  uint32_t words_ = 0;  // whole words in buf_
  bool half_ = false;   // buf_[words_] holds a first sample
  uint64_t written_ = 0;  // with a fault: the samples sent so far
  std::vector<uint16_t> samples_;       // a view's resampled ray
  std::vector<ShadedSample> shaded_ray_;  // a shaded ray's samples
};

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_HARDWARE_IMPROVED_SENDER_H_
