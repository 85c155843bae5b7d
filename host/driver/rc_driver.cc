// SPDX-License-Identifier: MIT
#include "host/driver/rc_driver.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "host/core/error.h"
#include "host/core/volume_layout.h"

namespace vrc::host {

namespace {

std::string Dims(const std::array<uint32_t, 3>& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

// The register word of a signed field of `bits` bits.
uint32_t Field(int32_t v, int bits) {
  return static_cast<uint32_t>(v) & ((1u << bits) - 1);
}

}  // namespace

std::vector<std::pair<uint32_t, uint32_t>> RcFrame::Words() const {
  std::vector<std::pair<uint32_t, uint32_t>> w;
  w.emplace_back(rc::kCtrl, (nearest ? 1u : 0u) | (skip ? 2u : 0u));
  w.emplace_back(rc::kStopAt, stop_at);
  w.emplace_back(rc::kSize, width | height << 16);
  for (uint32_t a = 0; a < 3; ++a) {
    w.emplace_back(rc::kDimX + 4 * a, dims[a]);
    w.emplace_back(rc::kBoxX + 4 * a, box_lo[a] | box_hi[a] << 16);
  }
  for (uint32_t i = 0; i < 9; ++i) w.emplace_back(rc::kUx + 4 * i, Field(basis[i], 18));
  const int32_t ranges[4] = {u_lo, v_lo, k_lo, k_hi};
  for (uint32_t i = 0; i < 4; ++i) w.emplace_back(rc::kULo + 4 * i, Field(ranges[i], 20));
  const uint32_t mode_bits = mode == RenderMode::kMip ? 1u : mode == RenderMode::kMinip ? 2u : 0u;
  w.emplace_back(rc::kShade, (reflect ? 1u << rtl::kRcShadeRefl : 0u) |
                                 (gradient_opacity ? 1u << rtl::kRcShadeGop : 0u) |
                                 mode_bits << rtl::kRcShadeMode |
                                 (values ? 1u << rtl::kRcShadeValues : 0u) |
                                 static_cast<uint32_t>(data_bits) << rtl::kRcShadeBits);
  w.emplace_back(rc::kReflZero, refl_zero);
  return w;
}

uint32_t RcFrame::ImageWords() const {
  const uint32_t n = width * height;
  return 2 * n + (values ? (n + 1) / 2 : 0);
}

void CheckRcVolume(const std::array<uint32_t, 3>& dims, const char* option) {
  MakeBrickLayout(dims, 0, option);
  for (int a = 0; a < 3; ++a) {
    if (dims[a] > rc::kMaxDim) {
      throw UsageError(std::string(option) + ": a " + Dims(dims) + " volume: axis " +
                       "xyz"[a] + " is " + std::to_string(dims[a]) + " voxels, the board's "
                       "occupancy map covers " + std::to_string(rc::kMaxDim));
    }
  }
}

RcFrame MakeRcFrame(const ViewGeometry& geo, const std::array<uint32_t, 3>& dims,
                    const Datapath& dp, bool skip, uint32_t stop_at, const char* option,
                    const RcModes& modes) {
  const uint32_t most = modes.values    ? rc::kPixelsValues
                        : modes.reflect ? rc::kPixelsShaded
                                        : rc::kPixels;
  if (geo.pixels() > most) {
    throw UsageError(std::string(option) + ": the view's image is " +
                     std::to_string(geo.width()) + "x" + std::to_string(geo.height()) + " = " +
                     std::to_string(geo.pixels()) + " pixels, the board's SRAM holds " +
                     std::to_string(most) +
                     (modes.values ? " with the values" : modes.reflect ? " with shading" : ""));
  }
  RcFrame f;
  const ViewBasis& b = geo.basis();
  for (int a = 0; a < 3; ++a) {
    f.basis[a] = b.u[a];
    f.basis[3 + a] = b.v[a];
    f.basis[6 + a] = b.d[a];
  }
  f.u_lo = static_cast<int32_t>(geo.u_lo());
  f.v_lo = static_cast<int32_t>(geo.v_lo());
  f.k_lo = static_cast<int32_t>(geo.k_lo());
  f.k_hi = static_cast<int32_t>(geo.k_hi());
  f.width = geo.width();
  f.height = geo.height();
  f.dims = dims;
  const BBox& box = geo.box();
  for (int a = 0; a < 3; ++a) {
    f.box_lo[a] = box.lo[a];
    f.box_hi[a] = box.hi[a] - 1;
  }
  f.nearest = dp.rounding == Rounding::kNearest;
  f.skip = skip;
  f.stop_at = stop_at;
  f.reflect = modes.reflect;
  f.gradient_opacity = modes.gradient_opacity;
  f.mode = modes.mode;
  f.values = modes.values;
  f.data_bits = modes.data_bits;
  f.refl_zero = modes.refl_zero;
  return f;
}

void RcDriver::Probe(int bits) {
  drv_.Probe(bits);
  const uint32_t id = drv_.Read(rtl::kRcRegIdAddr);
  if (((id >> 8) & 0xff) != rtl::kRcIdVersion) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08x", static_cast<unsigned>(id));
    throw Error(std::string("board: ID ") + hex + ": version is not the ray-casting core's (" +
                std::to_string(rtl::kRcIdVersion) + ")");
  }
}

uint64_t RcDriver::UploadVolume(const Volume& vol) {
  const BrickLayout layout = MakeBrickLayout(vol.dims(), 0, "--core raycast");
  const std::vector<uint16_t> words = PackBricks(vol, layout);
  std::vector<uint32_t> bus(words.size() / 2);
  for (size_t i = 0; i < bus.size(); ++i) {
    bus[i] = uint32_t{words[2 * i]} | uint32_t{words[2 * i + 1]} << 16;
  }
  const uint64_t before = drv_.bus_writes();
  drv_.Write(rc::kUpload, layout.base);
  // Every offset of the window is the upload: each block restarts at its base.
  for (size_t i = 0; i < bus.size(); i += rc::kBurstWords) {
    const size_t n = std::min<size_t>(rc::kBurstWords, bus.size() - i);
    drv_.WriteBlock(rc::kUploadWindow, bus.data() + i, n);
  }
  held_[rc::kUpload] = static_cast<uint32_t>(layout.base + layout.words());
  return drv_.bus_writes() - before;
}

uint64_t RcDriver::UploadTable(const MapTable& map) {
  if (table_ == map.entries()) return 0;
  drv_.UploadTable(map);
  table_ = map.entries();
  return map.size();
}

uint64_t RcDriver::UploadOccupancy(const std::vector<uint16_t>& words) {
  if (words.size() != rc::kOccWords) {
    throw Error("occupancy map: " + std::to_string(words.size()) + " words, the board has " +
                std::to_string(rc::kOccWords));
  }
  if (occ_ == words) return 0;
  std::vector<uint32_t> bus(words.begin(), words.end());
  drv_.WriteBlock(rc::kOccWindow, bus.data(), bus.size());
  occ_ = words;
  return bus.size();
}

uint64_t RcDriver::UploadReflectance(const std::vector<uint16_t>& reflect) {
  if (reflect.size() < kDirZero) {
    throw Error("reflectance map: " + std::to_string(reflect.size()) + " entries, the board has " +
                std::to_string(kDirZero));
  }
  if (reflect_.size() == kDirZero && std::equal(reflect_.begin(), reflect_.end(), reflect.begin())) {
    return 0;
  }
  std::vector<uint32_t> bus(kDirZero / 2);
  for (uint32_t k = 0; k < bus.size(); ++k) {
    bus[k] = uint32_t{reflect[2 * k]} << 16 | reflect[2 * k + 1];
  }
  for (uint32_t i = 0; i < bus.size(); i += rc::kBurstWords) {
    drv_.WriteBlock(rc::kSramWindow + 4 * (rc::kReflWord + i), bus.data() + i, rc::kBurstWords);
  }
  reflect_.assign(reflect.begin(), reflect.begin() + kDirZero);
  return bus.size();
}

uint64_t RcDriver::UploadGradientOpacity(const std::array<uint8_t, kMagEntries>& fg) {
  if (fg_.size() == fg.size() && std::equal(fg_.begin(), fg_.end(), fg.begin())) return 0;
  std::vector<uint32_t> bus(fg.begin(), fg.end());
  for (uint32_t i = 0; i < bus.size(); i += rc::kBurstWords) {
    drv_.WriteBlock(rc::kGopacWindow + 4 * i, bus.data() + i, rc::kBurstWords);
  }
  fg_.assign(fg.begin(), fg.end());
  return bus.size();
}

void RcDriver::WriteFrame(const RcFrame& f) {
  // An image (with its values) reaching the reflectance map's words
  // overwrites it: the board no longer holds it.
  if (rc::kImageWord + f.ImageWords() > rc::kReflWord) reflect_.clear();
  for (const auto& [addr, word] : f.Words()) {
    auto it = held_.find(addr);
    if (it != held_.end() && it->second == word) continue;
    drv_.Write(addr, word);
    held_[addr] = word;
  }
}

void RcDriver::Run() {
  drv_.Write(rc::kStart, 0);
  const uint32_t status = drv_.Read(rc::kWait);
  const uint32_t bad = rc::kStatusProtoErr | rc::kStatusCacheErr | rc::kStatusSdramErr;
  if ((status & bad) || !(status & rc::kStatusDone)) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(status));
    throw Error(std::string("board: STATUS ") + hex + " after the frame:" +
                (status & rc::kStatusProtoErr ? " a protocol error" : "") +
                (status & rc::kStatusCacheErr ? " a voxel cache error" : "") +
                (status & rc::kStatusSdramErr ? " an SDRAM controller error" : "") +
                (status & rc::kStatusDone ? "" : " not done"));
  }
}

AccumImage RcDriver::ReadImage(const RcFrame& f, int bits) {
  AccumImage img(f.width, f.height, bits);
  const uint64_t n = uint64_t{f.width} * f.height;
  std::vector<uint32_t> words(2 * n);
  for (uint64_t i = 0; i < words.size(); i += rc::kBurstWords) {
    const size_t m = static_cast<size_t>(std::min<uint64_t>(rc::kBurstWords, words.size() - i));
    drv_.ReadBlock(rc::kImageWindow + 4 * static_cast<uint32_t>(i), words.data() + i, m);
  }
  for (uint64_t p = 0; p < n; ++p) {
    img.data[4 * p] = static_cast<uint16_t>(words[2 * p] >> 16);
    img.data[4 * p + 1] = static_cast<uint16_t>(words[2 * p]);
    img.data[4 * p + 2] = static_cast<uint16_t>(words[2 * p + 1] >> 16);
    img.data[4 * p + 3] = static_cast<uint16_t>(words[2 * p + 1]);
  }
  return img;
}

std::vector<uint16_t> RcDriver::ReadValues(const RcFrame& f) {
  const uint32_t n = f.width * f.height;
  std::vector<uint32_t> words((n + 1) / 2);
  const uint32_t first = rc::kImageWord + 2 * n;
  for (uint32_t i = 0; i < words.size(); i += rc::kBurstWords) {
    const uint32_t m = std::min<uint32_t>(rc::kBurstWords, static_cast<uint32_t>(words.size()) - i);
    drv_.ReadBlock(rc::kSramWindow + 4 * (first + i), words.data() + i, m);
  }
  std::vector<uint16_t> values(n);
  for (uint32_t p = 0; p < n; ++p) {
    values[p] = static_cast<uint16_t>(p % 2 ? words[p / 2] : words[p / 2] >> 16);
  }
  return values;
}

void RcDriver::Forget() {
  reflect_.clear();
  fg_.clear();
  held_.clear();
  table_.clear();
  occ_.clear();
}

}  // namespace vrc::host
