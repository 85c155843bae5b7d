// SPDX-License-Identifier: MIT
#include "host/engines/hardware/single_sender.h"

#include <algorithm>

namespace vrc::host {

SingleSender::SingleSender(const RowJob& job, PciDriver& drv, BoardProbes* probes,
                           Readback readback)
    : j_(job),
      drv_(drv),
      probes_(probes),
      packed_(readback == Readback::kPackedAt8Bits && job.out->bits == 8) {}

uint64_t SingleSender::SendRow(uint32_t v) {
  uint64_t sent = 0;
  for (uint32_t u = j_.u_begin; u < j_.u_end; ++u) {
    const uint16_t* ray = nullptr;
    int64_t step = 1;
    if (j_.view) {
      // At an angle the host resamples the ray; its samples go as voxels.
      j_.view->Samples(u, v, &samples_);
      if (samples_.empty()) continue;  // no sample: A, C stay cleared
      runs_.assign(1, SampleRun{0, static_cast<uint32_t>(samples_.size())});
      ray = samples_.data();
    } else {
      if (j_.empty) {
        j_.empty->RayRuns(*j_.g, u, v, &runs_);
        if (runs_.empty()) continue;  // nothing visible: A, C stay cleared
      } else {
        runs_.assign(1, SampleRun{0, j_.g->samples_per_ray()});
      }
      ray = j_.vox + j_.g->FirstSample(u, v);
      step = j_.g->Step();
    }
    if (j_.window.on) probes_->SetTraceGate(j_.window.Contains(u, v));
    drv_.Clear();
    sent += SendRay(u, v, ray, step);
    j_.out->set(u, v, ReadAccum());
  }
  return sent;
}

uint64_t SingleSender::SendRay(uint32_t u, uint32_t v, const uint16_t* ray, int64_t step) {
  const bool check = j_.stop.checks();
  uint64_t sent = 0;
  for (const SampleRun& r : runs_) {
    for (uint32_t i = r.begin; i < r.end;) {
      const uint32_t n = check ? std::min(r.end - i, kStopCheck) : r.end - i;
      const uint64_t s0 = j_.fault ? probes_->samples() : 0;
      drv_.WriteVoxels(ray + step * static_cast<int64_t>(i), n, step);
      if (j_.fault && !j_.report->fired && j_.fault->sample >= s0 &&
          j_.fault->sample < s0 + n) {
        j_.report->fired = true;
        j_.report->u = u;
        j_.report->v = v;
        j_.report->ray_sample = i + static_cast<uint32_t>(j_.fault->sample - s0);
      }
      sent += n;
      i += n;
      if (check && (drv_.Read(regs::kAccBA) & 0xffff) >= j_.stop.at) return sent;
    }
  }
  return sent;
}

Accum SingleSender::ReadAccum() {
  if (!packed_) return drv_.ReadAccum();
  // a << 24 | R << 16 | G << 8 | B, each its accumulator's top 8 bits.
  const uint32_t w = drv_.ReadAccumPacked();
  return Accum{(w >> 16) & 0xff, (w >> 8) & 0xff, w & 0xff, w >> 24};
}

}  // namespace vrc::host
