// SPDX-License-Identifier: MIT
// The ray-casting core's coverage frames (coverage_rc_frames.h).
#include "tests/cross_sim/coverage_rc_frames.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/view.h"
#include "host/engines/hardware/rc_render.h"
#include "host/engines/renderer.h"

namespace vrc::host {
namespace {

// Two blobs' worth of distinct 12-bit values (each voxel its own).
Volume SmallVolume(uint32_t nx, uint32_t ny, uint32_t nz) {
  Volume v(nx, ny, nz, 12);
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        v.at(x, y, z) = static_cast<uint16_t>((x * 397 + y * 1291 + z * 2749 + 113) % 4096);
      }
    }
  }
  return v;
}

// Small opacities (A stays far from ONE), colours of the index.
MapTable Table() {
  MapTable m(12);
  for (uint32_t i = 0; i < m.size(); ++i) {
    m.set_entry(i, PackEntry(i & 255, (i >> 4) & 255, (i * 37) & 255, 2 + i % 11));
  }
  return m;
}

int32_t Sext(uint32_t w, int bits) {
  const uint32_t m = (1u << bits) - 1, v = w & m;
  return static_cast<int32_t>((v >> (bits - 1)) ? (v | ~m) : v);
}
uint32_t Field(int32_t v, int bits) { return static_cast<uint32_t>(v) & ((1u << bits) - 1); }

// The trilinear value (host/core/view.h TrilinearSample) with corner
// n = x + 2 y + 4 z of every cell's line having bit `bit` forced.
uint32_t Trilinear(const Volume& vol, const Q16Point& p, int line_bit, bool set) {
  uint32_t c0[3], c1[3];
  uint64_t w0[3], w1[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = static_cast<uint32_t>(p[a] >> 16);
    c1[a] = std::min(c0[a] + 1, vol.dim(a) - 1);
    const uint64_t f = static_cast<uint64_t>((p[a] >> 8) & 255);
    w0[a] = 256 - f;
    w1[a] = f;
  }
  uint64_t sum = 0;
  for (int n = 0; n < 8; ++n) {
    const int dx = n & 1, dy = (n >> 1) & 1, dz = n >> 2;
    uint64_t v = vol.at(dx ? c1[0] : c0[0], dy ? c1[1] : c0[1], dz ? c1[2] : c0[2]);
    if (line_bit >= 0 && line_bit / 16 == n) {
      const uint64_t m = uint64_t{1} << (line_bit % 16);
      v = set ? (v | m) : (v & ~m);
    }
    sum += (dx ? w1[0] : w0[0]) * (dy ? w1[1] : w0[1]) * (dz ? w1[2] : w0[2]) * v;
  }
  return static_cast<uint32_t>((sum + (uint64_t{1} << 23)) >> 24);
}

}  // namespace

FrameChecks::FrameChecks(sim::Board& board, RcDriver& drv, int bits)
    : board_(board), drv_(drv), bits_(bits), vol_(SmallVolume(6, 5, 4)), map_(Table()) {
  RenderParams p;
  p.view = BasisFromAngles(35, 25);
  p.datapath = Datapath{bits, Rounding::kNearest};
  p.skip = false;
  p = Validate(vol_, map_, p);
  base_ = PlanRcFrame(vol_, map_, p).frame;
  base_.stop_at = Datapath{bits, Rounding::kNearest}.One() + 1;  // no ray stops
  drv_.UploadVolume(vol_);
  drv_.UploadTable(map_);
  drv_.UploadOccupancy(std::vector<uint16_t>(rc::kOccWords, 0));
}

void FrameChecks::Check(bool ok, const std::string& what) {
  if (ok) return;
  if (++failures_ <= 40) std::fprintf(stderr, "rc_cov_harness: FAIL %s\n", what.c_str());
}

RcFrame FrameChecks::LongFrame() const {
  RcFrame f = base_;
  f.k_hi = f.k_lo + 1500;
  return f;
}

FrameChecks::Result FrameChecks::Render(const RcFrame& f, const sim::Fault* fault) {
  PciDriver& pci = drv_.pci();
  Result r;
  sim::RcTestPorts* ports = sim::RcPorts(board_);
  if (fault) {
    sim::Fault on = *fault;
    on.at_start = true;
    board_.InjectFault(on);
  }
  ports->LogSamples(&r.log);
  for (const auto& [a, w] : f.Words()) pci.Write(a, w);
  pci.Write(rc::kStart, 0);
  const uint32_t st = pci.Read(rc::kWait);
  ports->LogSamples(nullptr);
  r.fired = board_.fault_fired();
  if (fault) {
    // Off: a fault armed for a sample no frame reaches.
    sim::Fault off;
    off.reg = sim::Fault::kStop;
    off.kind = sim::Fault::kStuck0;
    off.sample = uint64_t{1} << 62;
    board_.InjectFault(off);
  }
  const uint32_t bad = rc::kStatusProtoErr | rc::kStatusCacheErr | rc::kStatusSdramErr;
  Check((st & rc::kStatusDone) && !(st & bad), "frame STATUS " + std::to_string(st));
  pci.Write(rc::kStatus, rc::kStatusDone | bad);
  r.image = drv_.ReadImage(f, bits_);
  r.samples = pci.Read(rc::kSamples);
  ++frames_;
  samples_ += r.log.size();
  return r;
}

void FrameChecks::Expect(const RcFrame& f, const Result& got, const Twist& t,
                         const std::string& what) {
  std::map<uint32_t, std::vector<const sim::RcSample*>> by_pixel;
  for (const sim::RcSample& s : got.log) by_pixel[s.pixel].push_back(&s);
  const Datapath dp{bits_, f.nearest ? Rounding::kNearest : Rounding::kTrunc};
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = int64_t{f.box_lo[a]} * 65536;
    hi[a] = int64_t{f.box_hi[a]} * 65536;
  }
  uint64_t expected_samples = 0;
  int bad = 0;
  for (uint32_t j = 0; j < f.height && bad < 3; ++j) {
    for (uint32_t i = 0; i < f.width && bad < 3; ++i) {
      const uint32_t pix = j * f.width + i;
      Accum acc;
      std::vector<uint32_t> want;
      for (int64_t k = f.k_lo; k <= f.k_hi && !t.none; ++k) {
        Q16Point p;
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          p[a] = (int64_t{f.u_lo} + i) * f.basis[a] + (int64_t{f.v_lo} + j) * f.basis[3 + a] +
                 k * f.basis[6 + a];
          inside = inside && p[a] >= lo[a] && p[a] <= hi[a];
        }
        if (!inside) continue;
        if (acc.a >= f.stop_at) break;
        uint32_t e = map_.entry(Trilinear(vol_, p, t.line_bit, t.line_set));
        if (t.entry) e = t.entry(e);
        want.push_back(e);
        dp.Sample(acc, e);
      }
      expected_samples += want.size();
      const auto it = by_pixel.find(pix);
      const size_t n = it == by_pixel.end() ? 0 : it->second.size();
      bool ok = n == want.size();
      for (size_t s = 0; ok && s < n; ++s) ok = it->second[s]->entry == want[s];
      const Accum img = got.image.at(i, j);
      if (!ok) {
        std::string seen;
        for (size_t s = 0; s < n; ++s) seen += " " + std::to_string(it->second[s]->entry & 0xffff);
        std::string exp;
        for (const uint32_t e : want) exp += " " + std::to_string(e & 0xffff);
        Check(false, what + ": pixel (" + std::to_string(i) + ", " + std::to_string(j) + "): " +
                         std::to_string(n) + " samples (entries' low halves" + seen +
                         "), the contract " + std::to_string(want.size()) + " (" + exp + ")");
        ++bad;
      } else if (img != acc) {
        Check(false, what + ": pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                         "): image A " + std::to_string(img.a) + " R " + std::to_string(img.r) +
                         ", the contract A " + std::to_string(acc.a) + " R " +
                         std::to_string(acc.r));
        ++bad;
      }
    }
  }
  Check(bad > 0 || (got.samples == expected_samples && got.log.size() == expected_samples),
        what + ": SAMPLES " + std::to_string(got.samples) + ", probes " +
            std::to_string(got.log.size()) + ", the contract " +
            std::to_string(expected_samples));
}

void FrameChecks::Same(const Result& a, const Result& b, const std::string& what) {
  bool same = a.samples == b.samples && a.image.data == b.image.data &&
              a.log.size() == b.log.size();
  for (size_t i = 0; same && i < a.log.size(); ++i) {
    same = a.log[i].pixel == b.log[i].pixel && a.log[i].entry == b.log[i].entry &&
           a.log[i].a == b.log[i].a && a.log[i].r == b.log[i].r;
  }
  Check(same, what + ": differs from the frame with the register written so");
}

void FrameChecks::FaultCase(const sim::Fault& fault, const RcFrame& twin, const Twist& t,
                            bool write_twin) {
  static const char* kKind[3] = {"flip", "stuck0", "stuck1"};
  static const char* kReg[6] = {"stop", "basis", "range", "occ", "line", "entry"};
  const std::string what = std::string("fault ") + kKind[fault.kind] + ":" +
                           kReg[fault.reg - sim::Fault::kStop] + ":" +
                           std::to_string(fault.bit);
  const Result got = Render(base_, &fault);
  Check(got.fired, what + ": never on");
  // A basis outside the contract's (a component beyond +-65536,
  // host/core/view.h CheckBasis) has no contract to hold the core to: the
  // fault is then checked against the register written so only.
  bool in_contract = true;
  for (const int32_t c : twin.basis) in_contract = in_contract && c >= -65536 && c <= 65536;
  if (in_contract) Expect(twin, got, t, what);
  if (write_twin) Same(got, Render(twin, nullptr), what);
}

void FrameChecks::Faults() {
  const Result clean = Render(base_, nullptr);
  Expect(base_, clean, {}, "the small frame");
  sim::Fault f;
  f.kind = sim::Fault::kFlip;
  // STOP_AT: a flipped bit stops rays (bits below B - 1) or changes nothing.
  f.reg = sim::Fault::kStop;
  for (f.bit = 0; f.bit < 17; ++f.bit) {
    RcFrame twin = base_;
    twin.stop_at ^= 1u << f.bit;
    FaultCase(f, twin, {}, true);
  }
  // The basis, 18 bits an axis: Ux, Uy, Uz, Vx, .. Dz.
  f.reg = sim::Fault::kBasis;
  for (f.bit = 0; f.bit < 162; ++f.bit) {
    RcFrame twin = base_;
    int32_t& c = twin.basis[f.bit / 18];
    c = Sext(Field(c, 18) ^ (1u << (f.bit % 18)), 18);
    FaultCase(f, twin, {}, true);
  }
  // The ranges {K_HI, K_LO, V_LO, U_LO}, 20 bits each: of flip, stuck1 and
  // stuck0 the first that keeps a ray to a few hundred samples.
  f.reg = sim::Fault::kRange;
  for (f.bit = 0; f.bit < 80; ++f.bit) {
    for (const sim::Fault::Kind kind :
         {sim::Fault::kFlip, sim::Fault::kStuck1, sim::Fault::kStuck0}) {
      RcFrame twin = base_;
      int32_t* fields[4] = {&twin.u_lo, &twin.v_lo, &twin.k_lo, &twin.k_hi};
      int32_t& c = *fields[f.bit / 20];
      const uint32_t m = 1u << (f.bit % 20), w = Field(c, 20);
      c = Sext(kind == sim::Fault::kFlip ? w ^ m : kind == sim::Fault::kStuck1 ? w | m : w & ~m,
               20);
      if (twin.k_hi - twin.k_lo > 400) continue;
      f.kind = kind;
      FaultCase(f, twin, {}, true);
      break;
    }
  }
  // The entry into the datapath: colour bits stuck at 1, opacity bits at 0
  // (an opacity above 128 is outside the contract).
  f.reg = sim::Fault::kEntry;
  for (f.bit = 0; f.bit < 32; ++f.bit) {
    f.kind = f.bit < 24 ? sim::Fault::kStuck1 : sim::Fault::kStuck0;
    const uint32_t m = 1u << f.bit;
    Twist t;
    t.entry = [m, set = f.bit < 24](uint32_t e) { return set ? e | m : e & ~m; };
    FaultCase(f, base_, t, false);
  }
  // The cache line's corners: value bits 0 .. 11 stuck at 1, 12 .. 15 (above
  // the 12-bit voxels) at 0.
  f.reg = sim::Fault::kLine;
  for (f.bit = 0; f.bit < 128; ++f.bit) {
    f.kind = f.bit % 16 < 12 ? sim::Fault::kStuck1 : sim::Fault::kStuck0;
    Twist t;
    t.line_bit = f.bit;
    t.line_set = f.kind == sim::Fault::kStuck1;
    FaultCase(f, base_, t, false);
  }
  // The occupancy bit with skipping on: stuck at 1 skips every sample of an
  // empty map; stuck at 0 skips none of a map that marks every block.
  RcFrame skipping = base_;
  skipping.skip = true;
  f.reg = sim::Fault::kOcc;
  f.bit = 0;
  f.kind = sim::Fault::kStuck1;
  Twist none;
  none.none = true;
  Expect(skipping, Render(skipping, nullptr), {}, "skipping an empty map");
  base_.skip = true;
  FaultCase(f, skipping, none, false);
  drv_.UploadOccupancy(std::vector<uint16_t>(rc::kOccWords, 0xffff));
  Expect(skipping, Render(skipping, nullptr), none, "skipping a full map");
  f.kind = sim::Fault::kStuck0;
  FaultCase(f, skipping, {}, false);
  base_.skip = false;
  drv_.UploadOccupancy(std::vector<uint16_t>(rc::kOccWords, 0));
}

void FrameChecks::Sizes() {
  PciDriver& pci = drv_.pci();
  RcFrame f = base_;
  f.u_lo = f.v_lo = f.k_lo = 0;
  f.k_hi = 2;
  f.box_lo = {0, 0, 0};
  f.box_hi = {vol_.dim(0) - 1, vol_.dim(1) - 1, vol_.dim(2) - 1};
  // A row of 32767 pixels 8 / 65536 of a voxel apart (all inside), a column
  // 8 / 65536 apart in z (inside to row 24576), a square of 181.
  struct Shape { uint32_t w, h; std::array<int32_t, 9> basis; };
  const Shape shapes[] = {{32767, 1, {8, 0, 0, 0, 0, 0, 0, 65536, 0}},
                          {1, 32767, {65536, 0, 0, 0, 0, 8, 0, 65536, 0}},
                          {181, 181, {2048, 0, 0, 0, 1024, 2048, 0, 0, 65536}}};
  // Every image word first a pattern, so that a pixel the core does not
  // write is caught.
  std::vector<uint32_t> pattern(2 * 32767, 0x5a5aa5a5u);
  for (const Shape& s : shapes) {
    pci.WriteBlock(rc::kImageWindow, pattern.data(), pattern.size());
    f.width = s.w;
    f.height = s.h;
    f.basis = s.basis;
    Expect(f, Render(f, nullptr), {},
           "the " + std::to_string(s.w) + " x " + std::to_string(s.h) + " image");
  }
  // A volume 256 voxels long, at an oblique view and along x with skipping.
  vol_ = SmallVolume(256, 3, 2);
  // Along its row y = z = 0 a ray whose colours clamp at B = 12 (cover
  // point cov_clamped): voxels 4000 + k, white entries whose opacities are
  // picked one after the other so that each sample's rounding up adds the
  // most, until A = ONE (nearest rounding).
  const Datapath dp{bits_, Rounding::kNearest};
  Accum acc;
  uint32_t n = 0;
  for (; n < 90 && acc.a < dp.One() && acc.r < dp.Max(); ++n) {
    uint32_t best = 1;
    double most = -1;
    for (uint32_t a = 1; a <= 128; ++a) {
      const uint32_t w = ((dp.One() - acc.a) * a + dp.Half()) >> 7;
      if (w == 0) continue;
      const double up = (((w * 255 + dp.Half()) >> 7) * 128.0 - w * 255.0) / w;
      if (up >= most) {  // a tie: the larger weight, nearer A = ONE
        most = up;
        best = a;
      }
    }
    vol_.at(n, 0, 0) = static_cast<uint16_t>(4000 + n);
    map_.set_entry(4000 + n, PackEntry(255, 255, 255, best));
    dp.Sample(acc, map_.entry(4000 + n));
  }
  // B = 8 and 12 clamp so; at B = 15, 16 no ray does (docs/NUMERICS.md,
  // "Colour saturation"), and the ray is then only checked as any other.
  const bool clamps = bits_ <= 12;
  Check(!clamps || acc.r == dp.Max(), "no ray of the contract clamps at B = " +
                                          std::to_string(bits_));
  drv_.UploadVolume(vol_);
  drv_.UploadTable(map_);
  RcFrame clamp = base_;
  clamp.width = clamp.height = 1;
  clamp.basis = {0, 0, 0, 0, 0, 0, 65536, 0, 0};
  clamp.u_lo = clamp.v_lo = clamp.k_lo = 0;
  clamp.k_hi = static_cast<int32_t>(n) - 1;
  clamp.nearest = true;
  clamp.box_lo = {0, 0, 0};
  clamp.box_hi = {255, 2, 1};
  clamp.dims = vol_.dims();
  const Result clamped = Render(clamp, nullptr);
  Expect(clamp, clamped, {}, "the clamping ray");
  Check(!clamps || clamped.image.at(0, 0).r == dp.Max(), "the clamping ray did not clamp");
  RenderParams p;
  p.view = BasisFromAngles(15, 10);
  p.datapath = Datapath{bits_, Rounding::kTrunc};
  p.skip = false;
  p = Validate(vol_, map_, p);
  RcFrame longv = PlanRcFrame(vol_, map_, p).frame;
  longv.stop_at = Datapath{bits_, Rounding::kTrunc}.One() + 1;
  Expect(longv, Render(longv, nullptr), {}, "the 256 x 3 x 2 volume");
  // And 256 long on y, then on z (every coordinate bit of each axis).
  for (int axis = 1; axis < 3; ++axis) {
    vol_ = axis == 1 ? SmallVolume(3, 256, 2) : SmallVolume(2, 3, 256);
    drv_.UploadVolume(vol_);
    RenderParams q;
    q.view = BasisFromAngles(axis == 1 ? 80 : 10, axis == 1 ? 15 : 75);
    q.datapath = Datapath{bits_, Rounding::kTrunc};
    q.skip = false;
    q = Validate(vol_, map_, q);
    RcFrame f2 = PlanRcFrame(vol_, map_, q).frame;
    f2.stop_at = q.datapath.One() + 1;
    Expect(f2, Render(f2, nullptr), {}, std::string("the volume 256 long on ") + "xyz"[axis]);
  }
}

}  // namespace vrc::host
