// SPDX-License-Identifier: MIT
#include "host/engines/hardware/rc_render.h"

#include <string>

#include "host/core/error.h"
#include "host/core/volume_layout.h"

namespace vrc::host {

void CheckRcRender(const Volume& vol, const RenderParams& p) {
  if (!p.view) {
    throw UsageError("--core raycast: renders a view (--view AZ,EL or --basis), not --dir " +
                     p.dir.Name());
  }
  if (p.shaded()) {
    throw UsageError("--shade: the ray-casting core composites unshaded (--core improved shades)");
  }
  if (p.mode != RenderMode::kComposite) {
    throw UsageError(std::string("--mode ") + RenderModeName(p.mode) +
                     ": the ray-casting core composites only (--core improved has MIP)");
  }
  CheckRcVolume(vol.dims(), "--core raycast");
}

uint64_t VolumeFingerprint(const Volume& vol) {
  uint64_t h = 1469598103934665603ull;
  const uint16_t* v = vol.data();
  const uint64_t n = vol.size();
  for (uint64_t i = 0; i < n; ++i) h = (h ^ v[i]) * 1099511628211ull;
  return h ^ (uint64_t{vol.nx()} << 40 | uint64_t{vol.ny()} << 20 | vol.nz());
}

RcPlan PlanRcFrame(const Volume& vol, const MapTable& map, const RenderParams& p) {
  RcPlan plan;
  plan.view = MakeViewSetup(vol, map, p);
  plan.frame = MakeRcFrame(*plan.view.geo, vol.dims(), p.datapath, p.skip, StopRule(p).at);
  plan.occ.assign(rc::kOccWords, 0);
  if (plan.view.skip) plan.occ = OccupancyWords(*plan.view.skip, rc::kOccBits);
  return plan;
}

void RenderRcOnBoard(RcDriver& drv, const Volume& vol, const MapTable& map, const RcPlan& plan,
                     int bits, uint64_t* fingerprint, RenderResult* res,
                     const std::function<void()>& frame_start) {
  PciDriver& pci = drv.pci();
  const uint64_t w0 = pci.bus_writes(), r0 = pci.bus_reads();
  const uint64_t print = VolumeFingerprint(vol);
  if (*fingerprint != print) {
    *fingerprint = 0;  // until the upload has finished
    drv.UploadVolume(vol);
    *fingerprint = print;
  }
  drv.UploadTable(map);
  drv.UploadOccupancy(plan.occ);
  const uint64_t w1 = pci.bus_writes(), r1 = pci.bus_reads();
  if (frame_start) frame_start();
  const uint64_t c1 = pci.cycles();
  // The frame alone: its registers, the board's work, the image.
  drv.WriteFrame(plan.frame);
  drv.Run();
  res->accum = drv.ReadImage(plan.frame, bits);
  RenderStats& s = res->stats;
  s.samples_visited = pci.Read(rc::kSamples);
  s.cycles = pci.cycles() - c1;
  s.bus_writes = pci.bus_writes() - w1;
  s.bus_reads = pci.bus_reads() - r1;
  s.bus_bytes = 4 * (s.bus_writes + s.bus_reads);
  s.upload_writes = w1 - w0;
  s.upload_bytes = 4 * (w1 - w0 + (r1 - r0));
}

}  // namespace vrc::host
