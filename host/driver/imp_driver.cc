// SPDX-License-Identifier: MIT
#include "host/driver/imp_driver.h"

#include <string>

#include "host/core/error.h"

namespace vrc::host {

uint32_t ImpPixelsPerPass(RenderMode mode, bool shading) {
  if (mode != RenderMode::kComposite) return rtl::kImpPixelsMip;
  return shading ? rtl::kImpPixelsShaded : rtl::kImpPixels;
}

uint32_t ImpImageWordsPerPixel(RenderMode mode) {
  return mode == RenderMode::kComposite ? 2 : 4;
}

std::vector<uint32_t> ImpReflectanceWords(const std::vector<uint16_t>& reflect) {
  if (reflect.size() != kDirEntries) {
    throw Error("reflectance map: " + std::to_string(reflect.size()) + " entries, expected " +
                std::to_string(kDirEntries));
  }
  std::vector<uint32_t> words(imp::kReflWords);
  for (uint32_t k = 0; k < imp::kReflWords; ++k) {
    words[k] = uint32_t{reflect[2 * k]} << 16 | reflect[2 * k + 1];
  }
  return words;
}

uint32_t ImpShadeBits(const ShadeTables& t) {
  return (t.shade ? 1u << rtl::kImpShadeReflect : 0u) |
         (t.gradient_opacity ? 1u << rtl::kImpShadeGopac : 0u);
}

uint32_t ImpModeValue(RenderMode mode) {
  switch (mode) {
    case RenderMode::kMip: return rtl::kImpModeMip;
    case RenderMode::kMinip: return rtl::kImpModeMinip;
    default: return rtl::kImpModeComposite;
  }
}

ImpPixel DecodeImpPixel(const uint32_t* words, uint32_t i, RenderMode mode) {
  const uint32_t* w = words + static_cast<size_t>(i) * ImpImageWordsPerPixel(mode);
  ImpPixel p;
  p.acc = Accum{w[0] >> 16, w[0] & 0xffff, w[1] >> 16, w[1] & 0xffff};
  if (mode != RenderMode::kComposite) p.m = static_cast<uint16_t>(w[2] >> 16);
  return p;
}

void ImpDriver::UploadTable(const MapTable& map) {
  map.Check("map");
  if (map.size() > (1u << 16)) {
    throw Error("map: entries " + std::to_string(map.size()) + ": more than bank A holds");
  }
  for (uint32_t e = 0; e < map.size(); ++e) drv_.Write(imp::kWindowA + 4 * e, map.entry(e));
}

void ImpDriver::UploadShading(const ShadeTables& t) {
  // Every check before the first write: a refused table leaves the board as it was.
  std::vector<uint32_t> words;
  if (t.shade) words = ImpReflectanceWords(t.reflect);
  if (t.gradient_opacity) {
    for (uint32_t m = 0; m < kMagEntries; ++m) {
      if (t.fg[m] > kFactorOne) {
        throw Error("gradient-opacity table: entry " + std::to_string(m) + " is " +
                    std::to_string(t.fg[m]) + ", above 128");
      }
    }
  }
  if (t.shade) {
    for (uint32_t k = 0; k < words.size(); ++k) drv_.Write(imp::kWindowRefl + 4 * k, words[k]);
    drv_.Write(imp::kReflZero, t.reflect[kDirZero]);
  }
  if (t.gradient_opacity) {
    for (uint32_t m = 0; m < kMagEntries; ++m) drv_.Write(imp::kGopac, m << 8 | t.fg[m]);
  }
  drv_.Write(imp::kShade, ImpShadeBits(t));
}

void ImpDriver::StartPass(uint32_t ray_len, uint32_t first_pixel) {
  drv_.Write(imp::kRayLen, ray_len);
  drv_.Write(imp::kStart, first_pixel);
}

void ImpDriver::SendVoxels(const uint16_t* voxels, size_t n) {
  for (size_t i = 0; i + 1 < n; i += 2) {
    drv_.Write(imp::kFifo, uint32_t{voxels[i + 1]} << 16 | voxels[i]);
  }
  if (n % 2 == 1) drv_.Write(imp::kVoxel1, voxels[n - 1]);
}

void ImpDriver::SendShaded(const ShadedSample* samples, size_t n) {
  uint32_t w[2];
  for (size_t i = 0; i < n; ++i) {
    PackImpShadedSample(samples[i].value, samples[i].dir, samples[i].mag, w);
    drv_.Write(imp::kFifoShaded, w[0]);
    drv_.Write(imp::kFifoShaded + 4, w[1]);
  }
}

void ImpDriver::WaitIdle() {
  // STATUS never waits; a board busy this long is hung.
  constexpr uint64_t kMaxPolls = uint64_t{1} << 26;
  for (uint64_t n = 0; drv_.ReadStatus() & imp::kStatusBusy; ++n) {
    if (n == kMaxPolls) throw Error("board: still busy after " + std::to_string(n) + " polls");
  }
}

std::vector<ImpPixel> ImpDriver::ReadImage(uint32_t n, RenderMode mode) {
  WaitIdle();
  const uint32_t per = ImpImageWordsPerPixel(mode);
  std::vector<uint32_t> words(static_cast<size_t>(n) * per);
  for (size_t k = 0; k < words.size(); ++k) {
    words[k] = drv_.Read(imp::kWindowB + 4 * static_cast<uint32_t>(k));
  }
  std::vector<ImpPixel> image(n);
  for (uint32_t i = 0; i < n; ++i) image[i] = DecodeImpPixel(words.data(), i, mode);
  return image;
}

}  // namespace vrc::host
