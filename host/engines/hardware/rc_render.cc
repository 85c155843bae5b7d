// SPDX-License-Identifier: MIT
#include "host/engines/hardware/rc_render.h"

#include <algorithm>
#include <memory>
#include <string>

#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/view.h"
#include "host/core/volume_layout.h"

namespace vrc::host {

RenderParams RcParams(const RenderParams& p) {
  RenderParams q = p;
  if (!q.view) q.view = DirBasis(p.dir);
  return q;
}

void CheckRcRender(const Volume& vol, const RenderParams&) {
  CheckRcVolume(vol.dims(), "--core raycast");
}

uint64_t VolumeFingerprint(const Volume& vol) {
  uint64_t h = 1469598103934665603ull;
  const uint16_t* v = vol.data();
  const uint64_t n = vol.size();
  for (uint64_t i = 0; i < n; ++i) h = (h ^ v[i]) * 1099511628211ull;
  return h ^ (uint64_t{vol.nx()} << 40 | uint64_t{vol.ny()} << 20 | vol.nz());
}

RcPlan PlanRcFrame(const Volume& vol, const MapTable& map, const RenderParams& asked) {
  RcPlan plan;
  const RenderParams p = RcParams(asked);
  plan.lossy = StopRule(p).lossy;
  // MIP / MinIP skip by the map's transparent run at the bottom (MinIP: top)
  // of the table when the values are not wanted, else not at all (DATAPATH
  // "MIP and MinIP"), as the software engine does.
  const bool mode = p.mode != RenderMode::kComposite;
  RenderParams q = p;
  std::shared_ptr<const MapTable> skip_map;
  if (mode && p.skip && !p.want_values) skip_map = ModeSkipMap(map, p.mode);
  if (mode) q.skip = skip_map != nullptr;
  plan.view = MakeViewSetup(vol, q.skip && mode ? *skip_map : map, q);
  if (!asked.view) {
    // DATAPATH "Views along an axis": the view of DirBasis over the box is
    // the box's footprint on the --dir image's face, pixel for pixel.
    const RayGeometry& g = plan.face.emplace(vol, asked.dir, asked.bbox);
    const ViewGeometry& geo = *plan.view.geo;
    if (geo.u_lo() != g.u0 || geo.v_lo() != g.v0 || geo.width() != g.u1 - g.u0 ||
        geo.height() != g.v1 - g.v0) {
      throw Error("--core raycast: --dir " + asked.dir.Name() + " --bbox " +
                  BBoxString(asked.bbox) + ": its axis view is not the box's footprint");
    }
  }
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

void RcImagePixel(const RcPlan& plan, uint32_t* u, uint32_t* v) {
  if (!plan.face) return;
  *u += plan.face->u0;
  *v += plan.face->v0;
}

bool RcViewPixel(const Volume& vol, const RenderParams& p, uint32_t* u, uint32_t* v) {
  if (p.view) return true;
  const RayGeometry g(vol, p.dir, p.bbox);
  if (*u < g.u0 || *u >= g.u1 || *v < g.v0 || *v >= g.v1) return false;
  *u -= g.u0;
  *v -= g.v0;
  return true;
}

namespace {

// The view's image (`c` values a pixel, the box's extent) at its place in
// the --dir image's whole face, every other pixel 0.
template <typename T>
void PlaceInFace(std::vector<T>* data, uint64_t c, const RayGeometry& g) {
  const uint64_t w = g.u1 - g.u0, h = g.v1 - g.v0;
  if (data->size() != w * h * c) throw Error("--core raycast: the image is not the box's");
  std::vector<T> face(uint64_t{g.width} * g.height * c, 0);
  for (uint64_t j = 0; j < h; ++j) {
    std::copy_n(data->data() + j * w * c, w * c,
                face.data() + ((g.v0 + j) * g.width + g.u0) * c);
  }
  data->swap(face);
}

}  // namespace

void FinishRcRender(const RcPlan& plan, RenderResult* res) {
  plan.view.FillStats(&res->stats);
  res->stats.lossy = plan.lossy;
  if (!plan.face) return;
  const RayGeometry& g = *plan.face;
  PlaceInFace(&res->accum.data, 4, g);
  res->accum.width = g.width;
  res->accum.height = g.height;
  if (!res->values.empty()) PlaceInFace(&res->values, 1, g);
  res->stats.view = false;
  res->stats.u_lo = res->stats.v_lo = 0;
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
