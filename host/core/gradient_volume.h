// SPDX-License-Identifier: MIT
// What a shaded or MIP render precomputes per volume (docs/DATAPATH.md
// "Shading"): every voxel's gradient, so that a sample at an angle reads its
// eight corners' gradients and not 32 voxels, and, for MIP's skipping by
// value at an angle, the least and greatest voxel around each block.
#ifndef VRC_HOST_CORE_GRADIENT_VOLUME_H_
#define VRC_HOST_CORE_GRADIENT_VOLUME_H_

#include <array>
#include <cstdint>
#include <vector>

#include "host/core/empty_space.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/core/volume.h"

namespace vrc::host {

// The voxel gradients (VoxelGradient) of a whole volume: three int32 a
// voxel (x, y, z), in the volume's voxel order. 12 bytes a voxel; built once
// per volume (a caller rendering one volume many times keeps it, as it keeps
// MinMaxBlocks).
class GradientVolume {
 public:
  // The most voxels whose gradients are held (3 GiB): a larger volume is
  // refused before anything is allocated.
  static constexpr uint64_t kMaxVoxels = uint64_t{1} << 28;

  GradientVolume() = default;
  // One pass over the volume on `threads` threads (0: all cores). Throws
  // Error naming --shade for a volume of more than kMaxVoxels.
  explicit GradientVolume(const Volume& vol, int threads = 0);

  const std::array<uint32_t, 3>& dims() const { return dims_; }
  int bits() const { return bits_; }
  // A cheap guard against another volume's gradients (it cannot see the data).
  bool Fits(const Volume& vol) const {
    return dims_ == vol.dims() && bits_ == vol.bits();
  }
  // Three components a voxel, at 3 * Volume::Index(x, y, z).
  const int32_t* data() const { return g_.data(); }
  Gradient At(uint64_t voxel) const {
    const int32_t* q = &g_[3 * voxel];
    return Gradient{q[0], q[1], q[2]};
  }

  // The contract's gradient at an inside Q16 point: exactly SampleGradient.
  Gradient Sample(const Q16Point& p) const {
    const uint32_t x0 = static_cast<uint32_t>(p[0] >> 16);
    const uint32_t y0 = static_cast<uint32_t>(p[1] >> 16);
    const uint32_t z0 = static_cast<uint32_t>(p[2] >> 16);
    const int64_t fx = (p[0] >> 8) & 255, fy = (p[1] >> 8) & 255, fz = (p[2] >> 8) & 255;
    const uint64_t sy = 3 * uint64_t{dims_[0]}, sz = sy * dims_[1];
    const int32_t* b = g_.data() + 3 * x0 + y0 * sy + z0 * sz;
    const uint64_t dx = x0 + 1 < dims_[0] ? 3 : 0;
    const uint64_t dy = y0 + 1 < dims_[1] ? sy : 0;
    const uint64_t dz = z0 + 1 < dims_[2] ? sz : 0;
    int32_t out[3];
    for (int c = 0; c < 3; ++c) {
      const auto row = [&](const int32_t* q) {
        return (256 - fx) * q[c] + fx * q[dx + c];  // |.| < 2^26
      };
      const int64_t c0 = (256 - fy) * row(b) + fy * row(b + dy);
      const int64_t c1 = (256 - fy) * row(b + dz) + fy * row(b + dz + dy);
      out[c] = FloorShift24((256 - fz) * c0 + fz * c1 + (int64_t{1} << 23));
    }
    return Gradient{out[0], out[1], out[2]};
  }
  // "maximum" quality's gradient at the same point: the corners' gradients
  // trilinear in double at P / 65536 exactly (all 16 fraction bits).
  std::array<double, 3> SampleExact(const Q16Point& p) const;

  // floor(v / 2^24) of a signed sum (an arithmetic shift, spelt out).
  static int32_t FloorShift24(int64_t v) {
    return static_cast<int32_t>(v >= 0 ? v >> 24 : -((-v + (int64_t{1} << 24) - 1) >> 24));
  }

 private:
  std::array<uint32_t, 3> dims_ = {0, 0, 0};
  int bits_ = 0;
  std::vector<int32_t> g_;
};

// MIP's skipping by value at an angle (docs/DATAPATH.md "MIP and MinIP"): per
// block, the least and greatest voxel of the block and its + neighbours on
// each axis (2 x 2 x 2 blocks, fewer at the far faces), which bound the
// value of every sample whose floor corner lies in the block.
class NeighbourBounds {
 public:
  explicit NeighbourBounds(const MinMaxBlocks& blocks);
  uint64_t Block(const Q16Point& p) const {
    const uint32_t bx = static_cast<uint32_t>(p[0] >> 16) / kBlockEdge;
    const uint32_t by = static_cast<uint32_t>(p[1] >> 16) / kBlockEdge;
    const uint32_t bz = static_cast<uint32_t>(p[2] >> 16) / kBlockEdge;
    return bx + uint64_t{nb_[0]} * (by + uint64_t{nb_[1]} * bz);
  }
  uint16_t min(uint64_t block) const { return mm_[2 * block]; }
  uint16_t max(uint64_t block) const { return mm_[2 * block + 1]; }

 private:
  std::array<uint32_t, 3> nb_{};
  std::vector<uint16_t> mm_;  // min, max a block
};

// The fixed-point shading stage of one sample (docs/DATAPATH.md "The shaded
// sample"): the entry of the sample's value and its gradient in, the shaded
// entry out. Every fixed-point engine's shaded path is this, per sample.
struct ShadeStage {
  const uint16_t* reflect = nullptr;  // null: no --shade (Fd = 128, Fs = 0)
  const uint8_t* fg = nullptr;        // null: no gradient opacity (Fg = 128)
  int voxel_bits = 8;
  Rounding rounding = Rounding::kTrunc;

  // `tables` must outlive the stage.
  static ShadeStage Of(const ShadeTables& tables, int voxel_bits, Rounding rounding) {
    ShadeStage s;
    if (tables.shade) s.reflect = tables.reflect.data();
    if (tables.gradient_opacity) s.fg = tables.fg.data();
    s.voxel_bits = voxel_bits;
    s.rounding = rounding;
    return s;
  }
  uint32_t Entry(uint32_t entry, const Gradient& g) const {
    uint32_t fd = kFactorOne, fs = 0, fg_ = kFactorOne;
    if (reflect) {
      const uint32_t w = reflect[DirectionIndex(g)];
      fd = w >> 8;
      fs = w & 0xff;
    }
    if (fg) fg_ = fg[MagnitudeIndex(g, voxel_bits)];
    return ShadeEntry(entry, fd, fs, fg_, rounding);
  }
};

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_GRADIENT_VOLUME_H_
