// SPDX-License-Identifier: MIT
#include "host/engines/hardware/rc_render.h"

#include <memory>
#include <string>

#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/view.h"
#include "host/core/volume_layout.h"

namespace vrc::host {

RenderParams RcParams(const Volume& vol, const RenderParams& p) {
  RenderParams q = p;
  if (q.view) return q;
  // A --dir image is the whole face, its pixels outside a box cleared; the
  // view of a box is the box's extent alone (DATAPATH "The trilinear value").
  if (!(p.bbox == BBox::Whole(vol))) {
    throw UsageError("--core raycast: --dir " + p.dir.Name() +
                     " with --bbox: give the view as --view or --basis (its image is the box's)");
  }
  q.view = DirBasis(p.dir);
  return q;
}

void CheckRcRender(const Volume& vol, const RenderParams& p) {
  if (!p.view) throw Error("--core raycast: no view basis (RcParams gives a --dir its own)");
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
  // MIP / MinIP skip by the map's transparent run at the bottom (MinIP: top)
  // of the table when the values are not wanted, else not at all (DATAPATH
  // "MIP and MinIP"), as the software engine does.
  const bool mode = p.mode != RenderMode::kComposite;
  RenderParams q = p;
  std::shared_ptr<const MapTable> skip_map;
  if (mode && p.skip && !p.want_values) skip_map = ModeSkipMap(map, p.mode);
  if (mode) q.skip = skip_map != nullptr;
  plan.view = MakeViewSetup(vol, q.skip && mode ? *skip_map : map, q);
  RcModes& modes = plan.modes;
  modes.mode = p.mode;
  modes.values = mode && p.want_values;
  modes.data_bits = vol.bits();
  if (p.shaded()) {
    plan.tables = MakeShadeTables(*p.shade, ViewerDirection(p));
    modes.reflect = plan.tables.shade;
    modes.gradient_opacity = plan.tables.gradient_opacity;
    if (plan.tables.shade) modes.refl_zero = plan.tables.reflect[kDirZero];
  }
  plan.frame = MakeRcFrame(*plan.view.geo, vol.dims(), p.datapath, q.skip, StopRule(p).at,
                           "--core raycast", modes);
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
  if (plan.modes.reflect) drv.UploadReflectance(plan.tables.reflect);
  if (plan.modes.gradient_opacity) drv.UploadGradientOpacity(plan.tables.fg);
  const uint64_t w1 = pci.bus_writes(), r1 = pci.bus_reads();
  if (frame_start) frame_start();
  const uint64_t c1 = pci.cycles();
  // The frame alone: its registers, the board's work, the image.
  drv.WriteFrame(plan.frame);
  drv.Run();
  res->accum = drv.ReadImage(plan.frame, bits);
  if (plan.modes.values) res->values = drv.ReadValues(plan.frame);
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
