// SPDX-License-Identifier: MIT
#include "host/engines/hardware/improved_sender.h"

#include <algorithm>

#include "host/core/error.h"

namespace vrc::host {

namespace {

// Bank B's 16-bit words below the reflectance map (WINDOW_REFL's first).
constexpr uint32_t kReflFirstWord = 2 * ((imp::kWindowRefl - imp::kWindowB) / 4);

// The bank B words a pass of `pixels` pixels writes (four 16-bit words a
// pixel, eight in MIP / MinIP).
uint64_t ImageWords16(uint64_t pixels, RenderMode mode) {
  return pixels * 2 * ImpImageWordsPerPixel(mode);
}

}  // namespace

void ImpShadedRay(const RowJob& job, uint32_t u, uint32_t v, std::vector<ShadedSample>* out) {
  const auto sample = [&](uint16_t value, const Gradient& g) {
    return ShadedSample{value, static_cast<uint16_t>(DirectionIndex(g)),
                        static_cast<uint8_t>(MagnitudeIndex(g, job.voxel_bits))};
  };
  out->clear();
  if (job.view) {
    job.view->WalkPoints(u, v, [&](uint16_t s, const Q16Point& p) {
      out->push_back(sample(s, job.grad->Sample(p)));
      return true;
    });
    return;
  }
  const uint32_t n = job.g->samples_per_ray();
  const int64_t first = job.g->FirstSample(u, v), step = job.g->Step();
  out->resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const int64_t at = first + step * i;
    (*out)[i] = sample(job.vox[at], job.grad->At(static_cast<uint64_t>(at)));
  }
}

void LoadImpStage(PciDriver& drv, const RowJob& job, ImpHeld* held) {
  if (const ShadeTables* t = job.shade) {
    // Every check before the first write (ImpDriver::UploadShading's order).
    for (uint32_t m = 0; t->gradient_opacity && m < kMagEntries; ++m) {
      if (t->fg[m] > kFactorOne) {
        throw Error("gradient-opacity table: entry " + std::to_string(m) + " is " +
                    std::to_string(t->fg[m]) + ", above 128");
      }
    }
    if (t->shade && held->reflect != t->reflect) {
      const std::vector<uint32_t> words = ImpReflectanceWords(t->reflect);
      drv.WriteBlock(imp::kWindowRefl, words.data(), words.size());
      drv.Write(imp::kReflZero, t->reflect[kDirZero]);
      held->reflect = t->reflect;
    }
    if (t->gradient_opacity && !std::equal(t->fg.begin(), t->fg.end(), held->fg.begin(),
                                           held->fg.end())) {
      for (uint32_t m = 0; m < kMagEntries; ++m) drv.Write(imp::kGopac, m << 8 | t->fg[m]);
      held->fg.assign(t->fg.begin(), t->fg.end());
    }
    const uint32_t bits = ImpShadeBits(*t);
    if (held->shade != bits) drv.Write(imp::kShade, bits);
    held->shade = bits;
  }
  // Plain samples take Fd = 128, Fs = 0, Fg = 128 whatever SHADE says.
  const uint32_t mode = ImpModeValue(job.mode);
  if (held->mode != mode) drv.Write(imp::kMode, mode);
  held->mode = mode;
}

ImprovedSender::ImprovedSender(const RowJob& job, PciDriver& drv, ImpHeld* held,
                               uint32_t max_burst_words, ImpHostTime* time)
    : j_(job),
      drv_(drv),
      held_(held),
      time_(time),
      axis_(job.view == nullptr),
      shaded_(job.shade != nullptr),
      max_words_(max_burst_words),
      max_pixels_(ImpPixelsPerPass(job.mode, job.shade && job.shade->shade)),
      buf_(max_words_) {
  // Whole shaded samples a burst.
  if (shaded_ && max_words_ % 2 != 0) throw Error("improved board: a burst of an odd number of words");
}

uint64_t ImprovedSender::SendRow(uint32_t v) {
  uint64_t sent = 0;
  if (axis_) {
    // Whole rows: this one starts a new pass unless it fits in bank B (a
    // row wider than a pass fills passes of its own).
    const uint32_t w = j_.u_end - j_.u_begin;
    if (!pixels_.empty() && pixels_.size() + w > max_pixels_) EndPass();
    const uint32_t n = j_.g->samples_per_ray();
    const int64_t step = j_.g->Step();
    for (uint32_t u = j_.u_begin; u < j_.u_end; ++u) {
      const int64_t first = j_.g->FirstSample(u, v);
      if (shaded_) {
        ImpShadedRay(j_, u, v, &shaded_ray_);
        SendShadedRay(u, v, shaded_ray_.data(), n);
      } else {
        SendRay(u, v, j_.vox + first, n, step);
      }
      sent += n;
    }
    return sent;
  }
  for (uint32_t u = j_.u_begin; u < j_.u_end; ++u) {
    uint32_t n = 0;
    if (shaded_) {
      ImpShadedRay(j_, u, v, &shaded_ray_);
      n = static_cast<uint32_t>(shaded_ray_.size());
    } else {
      j_.view->Samples(u, v, &samples_);
      n = static_cast<uint32_t>(samples_.size());
    }
    if (n == 0) {
      EndPass();  // no sample: the accumulators stay cleared, the run ends
      continue;
    }
    if (!pixels_.empty() && n != len_) EndPass();
    if (shaded_) {
      SendShadedRay(u, v, shaded_ray_.data(), n);
    } else {
      SendRay(u, v, samples_.data(), n, 1);
    }
    sent += n;
  }
  return sent;
}

void ImprovedSender::Room(uint32_t n) {
  if (pixels_.size() == max_pixels_) EndPass();
  if (pixels_.empty()) StartPass(n);
}

void ImprovedSender::Count(uint32_t u, uint32_t v, uint32_t i) {
  if (written_++ != j_.fault->sample) return;
  j_.report->fired = true;
  j_.report->u = u;
  j_.report->v = v;
  j_.report->ray_sample = i;
}

void ImprovedSender::SendRay(uint32_t u, uint32_t v, const uint16_t* ray, uint32_t n,
                             int64_t step) {
  Room(n);
  for (uint32_t i = 0; i < n; ++i, ray += step) {
    if (j_.fault) Count(u, v, i);
    Push(*ray);
  }
  pixels_.emplace_back(u, v);
}

void ImprovedSender::SendShadedRay(uint32_t u, uint32_t v, const ShadedSample* ray, uint32_t n) {
  Room(n);
  for (uint32_t i = 0; i < n; ++i) {
    if (j_.fault) Count(u, v, i);
    PushShaded(ray[i]);
  }
  pixels_.emplace_back(u, v);
}

void ImprovedSender::StartPass(uint32_t len) {
  if (!axis_ || len != len_) drv_.Write(imp::kRayLen, len);
  len_ = len;
  drv_.Write(imp::kStart, 0);
  if (time_) time_->PassStarted();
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

void ImprovedSender::PushShaded(const ShadedSample& s) {
  PackImpShadedSample(s.value, s.dir, s.mag, &buf_[words_]);
  words_ += 2;
  if (words_ == max_words_) Burst();
}

void ImprovedSender::Burst() {
  if (words_ == 0) return;
  // The samples the host gathers for this burst.
  if (time_) time_->BeforeBurst(shaded_ ? words_ / 2 : 2 * words_ + (axis_ && half_ ? 1 : 0));
  drv_.WriteBlock(shaded_ ? imp::kFifoShaded : imp::kFifo, buf_.data(), words_);
  words_ = 0;
}

void ImprovedSender::EndPass() {
  if (pixels_.empty()) return;
  const bool tail = half_;
  const uint16_t last = static_cast<uint16_t>(buf_[words_] & 0xffff);
  Burst();
  if (tail) {
    if (time_) time_->BeforeTail();
    drv_.Write(imp::kVoxel1, last);
    half_ = false;
  }
  // The pass's image in one block (the device splits it at the bridge's limit).
  const uint32_t n = static_cast<uint32_t>(pixels_.size());
  std::vector<uint32_t> image(static_cast<size_t>(n) * ImpImageWordsPerPixel(j_.mode));
  drv_.ReadBlock(imp::kWindowB, image.data(), image.size());
  for (uint32_t i = 0; i < n; ++i) {
    const ImpPixel px = DecodeImpPixel(image.data(), i, j_.mode);
    const auto [u, v] = pixels_[i];
    j_.out->set(u, v, px.acc);
    if (j_.values) (*j_.values)[uint64_t{v} * j_.out->width + u] = px.m;
  }
  if (ImageWords16(n, j_.mode) > kReflFirstWord) held_->reflect.clear();
  pixels_.clear();
}

}  // namespace vrc::host
