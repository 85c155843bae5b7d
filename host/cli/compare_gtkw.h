// SPDX-License-Identifier: MIT
// The GTKWave save files of `vrc compare --trace-dir`: one for the waveform
// of the ray it re-ran alone on the RTL engine, naming the signals of the
// core that ran it, and opening on the first difference.
#ifndef VRC_HOST_CLI_COMPARE_GTKW_H_
#define VRC_HOST_CLI_COMPARE_GTKW_H_

#include <string>

namespace vrc::cli {

// A save file for a waveform of vrc_top (the 1998 core) at width `bits`
// (time in ns, 2 ns a clock: sim/board.h): the bus; the voxel and its table
// entry, split into a, r, g, b in hex; the accumulators A, R, G, B, each
// beside the software engine's value for the same sample (the model's
// expect ports) and a line that is high where they differ; the fault port.
// With `marker_ns` >= 0 the window opens on it: the primary marker and
// marker A there, a little over three samples before it on screen and about
// twice that after, in a window of 1400 x 900 pixels; `end_ns` (>= 0) the
// dump's last sample, which the window does not run past. `title` heads the
// file. Also shipped, without a dump file or marker, as
// sim/vrc_datapath.gtkw.
std::string DatapathGtkw(const std::string& dumpfile, int bits, long long marker_ns,
                         const std::string& title, long long end_ns);

// The same for vrc_imp_top (the improved core, which has no expect ports:
// the software's values are in compare's report): the bus; the voxel FIFO;
// the sequencer's sample (its phase, the voxel, the bank A word of its
// entry); the shading stage (the direction index and the reflectance entry
// Fd:Fs it read, the gradient-opacity factor Fg, the shaded a':R', G', B'
// and the entry the datapath takes); the datapath's accumulators A, R,
// G, B; MIP's m; the fault ports. Also shipped as sim/vrc_imp_datapath.gtkw.
std::string ImprovedGtkw(const std::string& dumpfile, int bits, long long marker_ns,
                         const std::string& title, long long end_ns);

// The same for vrc_rc_top (the ray-casting core, its frame of one pixel):
// the bus; the ray generator (beat, pixel, step k, the position P, x in the
// low 40 bits, the cell, inside, the ray's end); the occupancy map's skip
// bit and the sample kept; the voxel cache (cell in, corners out, its hit
// and miss counters, a burst asked and returned); the SDRAM's pins (the
// command: CS, RAS, CAS, WE; bank, address, data); the interpolator (the
// value out); the datapath (the sample taken, its pixel and entry, the
// accumulators A, R, G, B); the fault ports. Also shipped as
// sim/vrc_rc_datapath.gtkw.
std::string RaycastGtkw(const std::string& dumpfile, int bits, long long marker_ns,
                        const std::string& title, long long end_ns);

}  // namespace vrc::cli

#endif  // VRC_HOST_CLI_COMPARE_GTKW_H_
