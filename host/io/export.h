// SPDX-License-Identifier: MIT
// Writing volumes for the tools people use (ParaView, 3D Slicer, ITK-SNAP,
// numpy): NRRD (.nrrd, or a detached .nhdr), MetaImage (.mha, .mhd) and
// NIfTI-1 (.nii, .nii.gz), each with the volume's spacing and orientation;
// and a NRRD header beside raw accumulators.
//
// The samples written are the stored values with the import's integer offset
// undone (int16 and int8 sources come out as int16 and int8 again); other
// volumes are written as uint8 (8 bits) or uint16. Orientation is written in
// each format's own world: LPS for NRRD and MetaImage, RAS for NIfTI. A
// volume of unknown orientation gets spacing alone (NIfTI: qform and sform
// codes 0).
#ifndef VRC_HOST_IO_EXPORT_H_
#define VRC_HOST_IO_EXPORT_H_

#include <string>
#include <vector>

#include "host/core/accum_image.h"
#include "host/core/volume.h"

namespace vrc::host {

// Writes `v`, read from `source`, to `out` in the format of its extension.
// A detached .nhdr made from a .vdt points into the .vdt's own voxels
// (`byte skip` over its header); from any other source, and for .mhd, the
// voxels go to a .raw beside the header. Refuses (before writing anything)
// an output, or its .raw, that is the source or the file its voxels came
// from. Every file is written atomically. Returns the files written.
std::vector<std::string> ExportVolume(const Volume& v, const std::string& source,
                                      const std::string& out);

// True if ExportVolume knows `out`'s extension.
bool IsExportName(const std::string& out);

// Beside the raw accumulators at `raw_path` (F.raw): F.nhdr, a NRRD header of
// 4 x W x H uint16 little-endian, axes labelled (channel Cr,Cg,Cb,A; u; v).
// Returns its path.
std::string WriteAccumNhdr(const AccumImage& a, const std::string& raw_path);
// The F.nhdr that WriteAccumNhdr writes beside `raw_path`.
std::string AccumNhdrPath(const std::string& raw_path);

// `vrc render --mode mip --values-out F.raw` (docs/DATAPATH.md "MIP and
// MinIP"): each ray's extreme value, width x height uint16 little-endian, x
// fastest, row 0 at the top, atomically ("-": standard output), and beside
// a file F.nhdr (AccumNhdrPath) describing it; `mode` "mip" or "minip"
// names it there. Returns the header's path ("" for standard output).
// Throws Error when `values` is not width x height.
std::string WriteValues(const std::vector<uint16_t>& values, uint32_t width, uint32_t height,
                        const std::string& mode, const std::string& raw_path);

}  // namespace vrc::host

#endif  // VRC_HOST_IO_EXPORT_H_
