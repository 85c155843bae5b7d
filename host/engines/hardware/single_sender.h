// SPDX-License-Identifier: MIT
// The 1998 driver's way of sending rays (the paper's CHardRender), for
// every board with the single core (the rtl engine's, the systemc engine's
// 1998 board): one ray at a time, a write to CLEAR, one write a voxel in
// visiting order, then the accumulators. With skipping on, only the runs
// outside the map's empty blocks go (host/core/empty_space.h), and A is
// read every kStopCheck samples when the ray may stop early.
#ifndef VRC_HOST_ENGINES_HARDWARE_SINGLE_SENDER_H_
#define VRC_HOST_ENGINES_HARDWARE_SINGLE_SENDER_H_

#include <cstdint>
#include <vector>

#include "host/core/empty_space.h"
#include "host/driver/pci_driver.h"
#include "host/engines/hardware/render_loop.h"

namespace vrc::host {

class SingleSender final : public RowSender {
 public:
  // How a ray's accumulators are read back.
  enum class Readback {
    kFull,           // two reads, ACC_RG and ACC_BA, at every width
    kPackedAt8Bits,  // one read of ACC_PACKED at B = 8 (the whole
                     // accumulators there), two otherwise: the 1998 driver
  };
  // `probes` (may be null) gates the trace to job.window and counts the
  // fault's sample; only a job with a window or a fault needs them.
  SingleSender(const RowJob& job, PciDriver& drv, BoardProbes* probes,
               Readback readback = Readback::kFull);

  uint64_t SendRow(uint32_t v) override;

 private:
  // The runs of ray (u, v) from `ray`, `step` apart, A read every
  // kStopCheck samples when it may stop.
  uint64_t SendRay(uint32_t u, uint32_t v, const uint16_t* ray, int64_t step);
  Accum ReadAccum();

  const RowJob& j_;
  PciDriver& drv_;
  BoardProbes* probes_;
  const bool packed_;
  std::vector<SampleRun> runs_;
  std::vector<uint16_t> samples_;  // a view's resampled ray
};

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_HARDWARE_SINGLE_SENDER_H_
