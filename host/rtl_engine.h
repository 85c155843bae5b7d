// The hardware engine (the paper's CHardRender): drives the Verilated
// coprocessor board through the emulated PCI bus. The only part of host/
// that knows the board is simulated.
#ifndef VRC_HOST_RTL_ENGINE_H_
#define VRC_HOST_RTL_ENGINE_H_

#include <memory>
#include <string>
#include <vector>

#include "host/renderer.h"

namespace vrc::host {

struct RtlOptions {
  std::string trace_path;  // empty: no trace; .fst or .vcd by extension
  std::string core = "single";  // or "interleaved" (rtl/il/, docs/FPGA.md)
};

// Widths B for which a Verilated model is built into this binary.
std::vector<int> RtlWidths();
bool RtlWidthAvailable(int bits);
// Whether the ray-interleaved core is built at width bits (host/rtl_il_engine.h).
bool RtlInterleavedWidthAvailable(int bits);

// Render() throws Error when no model of params.datapath.bits is built.
std::unique_ptr<Renderer> MakeRtlRenderer(const RtlOptions& options = {});

}  // namespace vrc::host

#endif  // VRC_HOST_RTL_ENGINE_H_
