// SPDX-License-Identifier: MIT
// How the improved board's driver sends rays (docs/BOARD.md "--core
// improved"), through the one PCI driver. The rays go in passes; a pass is
// START, the samples of its rays, ray after ray, two a word (the first in
// bits 15:0) in bursts of up to 64 words to the FIFO (an odd last sample
// alone to VOXEL1), then the pass's image, two words a pixel, read back from
// bank B in one block. A pass holds rays of one length (RAY_LEN) and at most
// bank B's kImpPixels pixels: along an axis whole rows, at any view
// direction runs of consecutive pixels with as many samples (a pixel
// without a sample ends a run).
//
// Time, the host beside the DMA (host/driver/bus_timing.h): before each
// burst the host gathers the samples it carries (strided_voxel_s each for
// rays along y or z and for resampled view rays, nothing along x, where the
// DMA reads them in place) and sets the burst up (burst_overhead_s); a burst
// starts when its data is ready and the bus is free. Along an axis the host
// fills the next buffer while the DMA sends the last, and gathers an odd
// last sample with the last burst; a view's host waits for each burst to
// end before it fills the next.
#ifndef VRC_HOST_ENGINES_SYSTEMC_IMPROVED_SENDER_H_
#define VRC_HOST_ENGINES_SYSTEMC_IMPROVED_SENDER_H_

#include <cstdint>
#include <utility>
#include <vector>

#include <systemc>

#include "host/driver/pci_driver.h"
#include "host/engines/hardware/render_loop.h"
#include "host/engines/systemc/tlm_device.h"

namespace vrc::host {

// Bank B's pixels, four 16-bit words each: the most a pass can hold.
inline constexpr uint32_t kImpPixels = 32768;

class ImprovedSender final : public RowSender {
 public:
  // `dev` is the device behind `drv`, for the host's time.
  ImprovedSender(const RowJob& job, PciDriver& drv, TlmDevice& dev);

  uint64_t SendRow(uint32_t v) override;
  void Finish() override { EndPass(); }

 private:
  // Pixel (u, v)'s ray: `n` samples from `ray`, `step` apart.
  void SendRay(uint32_t u, uint32_t v, const uint16_t* ray, uint32_t n, int64_t step);
  // RAY_LEN (when it changes; at every pass of a view), START.
  void StartPass(uint32_t len);
  // One sample into the burst buffer; a full buffer goes out.
  void Push(uint16_t sample);
  // The buffer's whole words to the FIFO, one burst, when the data is ready.
  void Burst();
  // The last burst, the odd sample, the image read back into job.out.
  void EndPass();

  const RowJob& j_;
  PciDriver& drv_;
  TlmDevice& dev_;
  const bool axis_;  // rays along an axis (else resampled view rays)
  const uint32_t max_words_;
  const sc_core::sc_time gather_, burst_host_, write_host_;

  // The pass: its pixels in order, their ray length, the burst buffer.
  std::vector<std::pair<uint32_t, uint32_t>> pixels_;
  uint32_t len_ = 0;  // RAY_LEN on the board (0: not written yet)
  std::vector<uint32_t> buf_;
  uint32_t words_ = 0;  // whole words in buf_
  bool half_ = false;   // buf_[words_] holds a first sample
  // The host's time: its data ready for the last burst, that burst's start.
  sc_core::sc_time host_, last_burst_;
  std::vector<uint16_t> samples_;  // a view's resampled ray
};

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_SYSTEMC_IMPROVED_SENDER_H_
