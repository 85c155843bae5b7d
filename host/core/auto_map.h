// SPDX-License-Identifier: MIT
// Map tables that fit the data: a preset's curves laid over a window LO..HI
// of the volume's values (transparent below LO, the colour and opacity ramps
// across the window, the top colour and opacity above HI), the window given,
// taken from percentiles, or chosen from the histogram.
#ifndef VRC_HOST_CORE_AUTO_MAP_H_
#define VRC_HOST_CORE_AUTO_MAP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "host/core/map_table.h"
#include "host/core/value_mapping.h"
#include "host/core/volume.h"

namespace vrc::host {

struct Window {
  uint32_t lo = 0, hi = 0;  // lo < hi, both within 0 .. 2^bits-1
  std::string method;       // how it was chosen, for messages and --json
};

// The automatic window: LO is Otsu's threshold of the volume's histogram
// (the value that best splits it into a background class at or below LO
// and an object class above, by between-class variance), HI the 99.5th
// percentile of the voxels above LO. Degenerate data (one value, nothing
// above the threshold) falls back to the data's min .. max, widened to at
// least one step inside the bits.
Window AutoWindow(const Volume& v);
// The same of a histogram: the count of each value 0 .. 2^bits-1 (a volume
// read a part at a time, or by several processes).
Window AutoWindowOfCounts(const std::vector<uint64_t>& counts);
// The histogram AutoWindow takes: the count of each value 0 .. 2^bits-1.
std::vector<uint64_t> ValueCounts(const Volume& v);
// Otsu's threshold of per-value counts: the largest value of the lower class.
uint32_t OtsuThreshold(const std::vector<uint64_t>& counts);
// The window between two percentiles (0 <= p_lo < p_hi <= 100) of the
// voxel values (the nearest-rank value of each).
Window PercentileWindow(const Volume& v, double p_lo, double p_hi);

// Parses "LO:HI" of stored values for data of `bits`; throws UsageError
// naming `option`, `data` (the volume's name) and the value when malformed,
// reversed or outside the bits.
Window ParseWindow(const std::string& text, int bits, const std::string& option,
                   const std::string& data);
// Parses "LO:HI" in the file's own values of `v` (host/core/value_mapping.h:
// int16 signed, scaled NIfTI and floats as the file has them) and returns the
// stored window: each edge round((value - offset) / scale), clamped to
// 0..2^bits-1 (floats; a window beyond the data is cut to it). Throws
// UsageError naming `option`, the text and `data` when it is malformed,
// reversed, outside the values the type can have (integer types: int16
// -32768..32767, ...), or misses the data (HI at or below its min, or LO at
// or above its max): "--window 3000:8000: outside the data's values
// -1024..3071 (walnut.nii)".
Window ParseWindow(const std::string& text, const Volume& v, const std::string& option,
                   const std::string& data);
// Parses "P1,P2" (percent, 0 <= P1 < P2 <= 100); throws Error naming `option`.
void ParsePercentiles(const std::string& text, const std::string& option,
                      double* p_lo, double* p_hi);

// Preset `name` (host/core/map_table.h) over window `w` of a 2^bits table:
// opacity 0 at and below w.lo rising linearly to the preset's top opacity at
// w.hi, the colour curves squeezed from 0 .. 2^bits-1 into w.lo .. w.hi.
MapTable WindowedPreset(const std::string& name, int bits, const Window& w);

// "window 1234:22000 (otsu ...)", the line commands print on stderr; with a
// mapping that is not the identity the edges are the file's values and the
// stored ones follow: "window -1024:3071 (stored 31744:35839) (...)".
std::string WindowText(const Window& w);
std::string WindowText(const Window& w, const ValueMapping& m);

// What render, sheet, analyze, compare and the viewer use without --map:
// gray over AutoWindow(v). `chosen` (if given) receives the window.
MapTable AutoMap(const Volume& v, Window* chosen = nullptr);

// The automatic map of a MIP or MinIP (`mip` true): every entry above the
// window's low end (opacity above 0) made opaque, so that the one sample a
// MIP composites shows the grey of its value (docs/CLI.md); the entries
// below stay clear. render, Python and the viewer apply it alike.
void MakeOpaqueForMip(MapTable* map);

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_AUTO_MAP_H_
