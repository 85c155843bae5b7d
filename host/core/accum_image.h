// SPDX-License-Identifier: MIT
// The result of a render: the accumulator image of a fixed-point engine or
// the real-valued one of "maximum", and the render's statistics. Below the
// engines, so that images and exports (host/io/) need no engine.
#ifndef VRC_HOST_CORE_ACCUM_IMAGE_H_
#define VRC_HOST_CORE_ACCUM_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "host/core/datapath.h"

namespace vrc::host {

// The exact result of a fixed-point render: four accumulators a pixel, in the
// order Cr, Cg, Cb, A, rows top to bottom, pixels left to right.
struct AccumImage {
  uint32_t width = 0, height = 0;
  int bits = kStandardBits;
  std::vector<uint16_t> data;
  AccumImage() = default;
  AccumImage(uint32_t w, uint32_t h, int b)
      : width(w), height(h), bits(b), data(uint64_t{w} * h * 4, 0) {}
  Accum at(uint32_t u, uint32_t v) const {
    const uint16_t* p = &data[(uint64_t{v} * width + u) * 4];
    return Accum{p[0], p[1], p[2], p[3]};
  }
  void set(uint32_t u, uint32_t v, const Accum& a) {
    uint16_t* p = &data[(uint64_t{v} * width + u) * 4];
    p[0] = static_cast<uint16_t>(a.r);
    p[1] = static_cast<uint16_t>(a.g);
    p[2] = static_cast<uint16_t>(a.b);
    p[3] = static_cast<uint16_t>(a.a);
  }
};

// Premultiplied colour and opacity in 0..1, four doubles a pixel (r, g, b, o).
struct FloatImage {
  uint32_t width = 0, height = 0;
  std::vector<double> data;
  FloatImage() = default;
  FloatImage(uint32_t w, uint32_t h)
      : width(w), height(h), data(uint64_t{w} * h * 4, 0.0) {}
};

struct RenderStats {
  uint64_t samples_total = 0;    // samples a brute-force render takes
  uint64_t samples_visited = 0;  // samples actually composited
  double seconds = 0;            // the render alone
  // Hardware engines only.
  uint64_t bus_writes = 0, bus_reads = 0, cycles = 0;
  // The ray-casting core (--core raycast): the frame's bytes on the bus, and
  // the upload's (volume, table, occupancy map) apart from them.
  uint64_t bus_bytes = 0, upload_writes = 0, upload_bytes = 0;
  double modeled_seconds = 0;
  // The systemc engine's ray-casting board: the uploads' modeled seconds
  // (before modeled_seconds, the frame's) and the board's clock.
  double upload_modeled_seconds = 0, clock_hz = 0;
  // The RTL engine: the model flavour it ran ("render" or "checked",
  // sim/board.h ModelFlavour); empty for the others.
  std::string model_flavour;
  bool lossy = false;
  // A render of any view direction: the image's first pixel's (u, v) in
  // the view (the image is the box's extent; samples_total counts the
  // samples inside).
  bool view = false;
  int64_t u_lo = 0, v_lo = 0;
};

struct RenderResult {
  bool fixed_point = true;
  AccumImage accum;  // fixed_point
  FloatImage real;   // !fixed_point (maximum quality)
  // --mode mip / minip (docs/DATAPATH.md "MIP and MinIP"): each ray's m,
  // W x H, x fastest, row 0 at the top (0 for a ray with no inside sample;
  // maximum quality: floor(m_d + 0.5)). Empty in composite mode.
  std::vector<uint16_t> values;
  RenderStats stats;
  std::string engine;
};

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_ACCUM_IMAGE_H_
