// SPDX-License-Identifier: MIT
#include "host/engines/systemc/improved_sender.h"

#include <algorithm>

#include "rtl/vrc_pkg.h"

namespace vrc::host {

namespace {

using sc_core::sc_time;
using sc_core::SC_SEC;

// The improved board's registers the PCI driver does not name (rtl/vrc_pkg.sv).
constexpr uint32_t kStart = rtl::kImpRegStartAddr;
constexpr uint32_t kRayLen = rtl::kImpRegRayLenAddr;
constexpr uint32_t kVoxel1 = rtl::kImpRegVoxel1Addr;
constexpr uint32_t kFifo = rtl::kImpFifo;
constexpr uint32_t kWindowB = rtl::kImpWindowB;

}  // namespace

ImprovedSender::ImprovedSender(const RowJob& job, PciDriver& drv, TlmDevice& dev)
    : j_(job),
      drv_(drv),
      dev_(dev),
      axis_(job.view == nullptr),
      max_words_(static_cast<uint32_t>(dev.timing().pci.max_burst_words)),
      gather_(axis_ && job.g->dir.axis == 0 ? 0.0 : dev.timing().host.strided_voxel_s, SC_SEC),
      burst_host_(dev.timing().host.burst_overhead_s, SC_SEC),
      write_host_(dev.timing().host.write_overhead_s, SC_SEC),
      buf_(max_words_) {}

uint64_t ImprovedSender::SendRow(uint32_t v) {
  uint64_t sent = 0;
  if (axis_) {
    // Whole rows: this one starts a new pass unless it fits in bank B.
    const uint32_t w = j_.u_end - j_.u_begin;
    if (!pixels_.empty() && pixels_.size() + w > kImpPixels) EndPass();
    const uint32_t n = j_.g->samples_per_ray();
    for (uint32_t u = j_.u_begin; u < j_.u_end; ++u) {
      SendRay(u, v, j_.vox + j_.g->FirstSample(u, v), n, j_.g->Step());
      sent += n;
    }
    return sent;
  }
  for (uint32_t u = j_.u_begin; u < j_.u_end; ++u) {
    j_.view->Samples(u, v, &samples_);
    const uint32_t n = static_cast<uint32_t>(samples_.size());
    if (n == 0) {
      EndPass();  // no sample: the accumulators stay cleared, the run ends
      continue;
    }
    if (!pixels_.empty() && (n != len_ || pixels_.size() == kImpPixels)) EndPass();
    SendRay(u, v, samples_.data(), n, 1);
    sent += n;
  }
  return sent;
}

void ImprovedSender::SendRay(uint32_t u, uint32_t v, const uint16_t* ray, uint32_t n,
                             int64_t step) {
  if (pixels_.empty()) StartPass(n);
  for (uint32_t i = 0; i < n; ++i, ray += step) Push(*ray);
  pixels_.emplace_back(u, v);
}

void ImprovedSender::StartPass(uint32_t len) {
  if (!axis_ || len != len_) drv_.Write(kRayLen, len);
  len_ = len;
  drv_.Write(kStart, 0);
  host_ = dev_.Now();
  last_burst_ = host_;
}

void ImprovedSender::Push(uint16_t sample) {
  if (!half_) {
    buf_[words_] = sample;
    half_ = true;
    return;
  }
  buf_[words_++] |= uint32_t{sample} << 16;
  half_ = false;
  if (words_ == max_words_) Burst();
}

void ImprovedSender::Burst() {
  if (words_ == 0) return;
  const uint32_t gathered = 2 * words_ + (axis_ && half_ ? 1 : 0);
  const sc_time free = axis_ ? last_burst_ : dev_.Now();
  host_ = std::max(host_, free) + gather_ * static_cast<double>(gathered) + burst_host_;
  last_burst_ = std::max(dev_.Now(), host_);
  dev_.StartNextAt(host_);
  drv_.WriteBlock(kFifo, buf_.data(), words_);
  words_ = 0;
}

void ImprovedSender::EndPass() {
  if (pixels_.empty()) return;
  const bool tail = half_;
  const uint16_t last = static_cast<uint16_t>(buf_[words_] & 0xffff);
  Burst();
  if (tail) {
    dev_.StartNextAt(std::max(dev_.Now(), host_) + write_host_);
    drv_.Write(kVoxel1, last);
    half_ = false;
  }
  // The pass's image in one block (the device splits it at the bridge's limit).
  const uint32_t words = static_cast<uint32_t>(pixels_.size()) * 2;
  std::vector<uint32_t> image(words);
  drv_.ReadBlock(kWindowB, image.data(), words);
  for (size_t i = 0; i < pixels_.size(); ++i) {
    const uint32_t rg = image[2 * i], ba = image[2 * i + 1];
    j_.out->set(pixels_[i].first, pixels_[i].second,
                Accum{rg >> 16, rg & 0xffff, ba >> 16, ba & 0xffff});
  }
  pixels_.clear();
}

}  // namespace vrc::host
