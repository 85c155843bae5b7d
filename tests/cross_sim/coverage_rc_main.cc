// SPDX-License-Identifier: MIT
// The raycast harness's second half (scripts/coverage.sh, after the sweep):
// what `vrc regress` cannot reach, on the ray-casting core's coverage model
// (sim/board_rc.h MakeBoardRcCoverage), every value read back checked.
//
//   registers   every RW register with walking and seeded random words, read
//               back through its documented width; the refusals (read-only,
//               unknown and above-page registers, SHADE of mode 3 or r
//               outside 8 .. 16, UPLOAD unaligned or past 24 bits, upload
//               data without an address, UPLOAD moved in a burst, START of no
//               or too many pixels or with a burst half full, the occupancy
//               window's unused bits, everything while a frame runs) each
//               with STATUS.PROTO_ERR set and nothing changed
//   faults      the fault block (rtl/raycast/vrc_rc_fault.sv) on every bit of
//               STOP_AT, the basis, the ranges, the cache line and the entry,
//               and the occupancy bit, on from the frame's start: each frame
//               checked against the contract (coverage_rc_frames.h) for the
//               register as the fault makes it, and a held register's fault
//               against the same frame with that register written so
//               (samples, probes, image, SAMPLES)
//   sizes       images of 32767 x 1, 1 x 32767 and 181 x 181 pixels (the
//               pixel order's and the generator's counters to their top
//               bits) and a volume 256 voxels long, checked the same way
//
// Usage: rc_cov_harness OUT.dat [BITS (default 12)]; VRC_SEED seeds the
// random register words (printed).
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/hardware/rc_render.h"
#include "host/engines/rtl/board_device.h"
#include "sim/board_rc.h"
#include "tests/cross_sim/coverage_rc_frames.h"

namespace vrc::host {
namespace {

int failures = 0;
void Check(bool ok, const std::string& what) {
  if (ok) return;
  if (++failures <= 40) std::fprintf(stderr, "rc_cov_harness: FAIL %s\n", what.c_str());
}
std::string Hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", static_cast<unsigned>(v));
  return b;
}

struct Rig {
  PciDriver& pci;
  RcDriver& drv;
  // PROTO_ERR as it is, then cleared.
  bool TakeProtoErr() {
    const bool e = (pci.Read(rc::kStatus) & rc::kStatusProtoErr) != 0;
    pci.Write(rc::kStatus, rc::kStatusProtoErr);
    return e;
  }
  // A write the board must take (no PROTO_ERR) and read back as `want`.
  void Takes(uint32_t addr, uint32_t word, uint32_t want) {
    pci.Write(addr, word);
    const uint32_t got = pci.Read(addr);
    Check(!TakeProtoErr(), "write " + Hex(word) + " to " + Hex(addr) + " refused");
    Check(got == want, "register " + Hex(addr) + " wrote " + Hex(word) + " read " + Hex(got) +
                           ", expected " + Hex(want));
  }
  // A write the board must refuse, `addr` keeping what it read before.
  void Refuses(uint32_t addr, uint32_t word, const std::string& what) {
    const uint32_t before = pci.Read(addr);
    pci.Write(addr, word);
    const bool e = TakeProtoErr();
    Check(e, what + ": not refused");
    Check(pci.Read(addr) == before, what + ": the refused write changed " + Hex(addr));
  }
};

uint32_t SignExtend(uint32_t w, int bits) {
  const uint32_t m = (1u << bits) - 1, v = w & m;
  return (v >> (bits - 1)) ? (v | ~m) : v;
}

void Registers(Rig& r, int bits, std::mt19937& rng) {
  const uint32_t id = r.pci.Read(rtl::kRcRegIdAddr);
  Check(id == (regs::kIdMagic << 16 | rtl::kRcIdVersion << 8 | static_cast<uint32_t>(bits)),
        "ID " + Hex(id));
  std::vector<uint32_t> words = {0, 0xffffffffu, 0xaaaaaaaau, 0x55555555u};
  for (int i = 0; i < 6; ++i) words.push_back(rng());
  for (const uint32_t w : words) {
    r.Takes(rc::kCtrl, w, w & 3);
    r.Takes(rc::kStopAt, w, w & 0x1ffff);
    r.Takes(rc::kSize, w, w & 0x7fff7fff);
    r.Takes(rc::kReflZero, w, w & 0xffff);
    for (uint32_t a = 0; a < 3; ++a) {
      r.Takes(rc::kDimX + 4 * a, w, w & 0x3ff);
      r.Takes(rc::kBoxX + 4 * a, w, w);
    }
    for (uint32_t i = 0; i < 9; ++i) r.Takes(rc::kUx + 4 * i, w, SignExtend(w, 18));
    for (uint32_t i = 0; i < 4; ++i) r.Takes(rc::kULo + 4 * i, w, SignExtend(w, 20));
    r.Takes(rc::kUpload, w & 0xfffff8, w & 0xfffff8);
  }
  // SHADE: flags 0, 1, 4, a mode of 0 .. 2, r of 8 .. 16.
  for (uint32_t b = 8; b <= 16; ++b) {
    for (uint32_t mode = 0; mode < 3; ++mode) {
      const uint32_t w = b << 8 | mode << 2 | ((b & 1) ? 0x13u : 0u);
      r.Takes(rc::kShade, w, w);
    }
  }
  r.Refuses(rc::kShade, 12u << 8 | 3u << 2, "SHADE mode 3");
  r.Refuses(rc::kShade, 7u << 8, "SHADE r = 7");
  r.Refuses(rc::kShade, 17u << 8, "SHADE r = 17");
  r.Refuses(rc::kShade, 31u << 8, "SHADE r = 31");
  r.Refuses(rc::kShade, 12u << 8 | 1u << 13, "SHADE bit 13");
  r.Refuses(rc::kShade, 12u << 8 | 1u << 31, "SHADE bit 31");
  r.Refuses(rc::kShade, 12u << 8 | 1u << 5, "SHADE bit 5");
  r.Takes(rc::kShade, 12u << 8, 12u << 8);
  // UPLOAD and the upload window.
  r.Refuses(rc::kUpload, 4, "UPLOAD 4 (unaligned)");
  r.Refuses(rc::kUpload, 1u << 24, "UPLOAD 2^24");
  r.Refuses(rc::kUpload, 0x80000008u, "UPLOAD bit 31");
  r.pci.Write(rc::kUploadWindow, 0x12345678);
  Check(r.TakeProtoErr(), "upload data after a refused UPLOAD: not refused");
  r.Takes(rc::kUpload, 0x100, 0x100);
  r.pci.Write(rc::kUploadWindow, 1);
  r.pci.Write(rc::kUploadWindow + 4, 2);
  r.Refuses(rc::kStart, 0, "START with a burst half full");
  r.pci.Write(rc::kUpload, 0x108);  // moved in a burst: its words dropped
  Check(r.TakeProtoErr(), "UPLOAD moved in a burst: no PROTO_ERR");
  Check(r.pci.Read(rc::kUpload) == 0x108, "UPLOAD after the move");
  for (uint32_t i = 0; i < 4; ++i) r.pci.Write(rc::kUploadWindow + 4 * i, 0xffffffffu);
  Check(!r.TakeProtoErr(), "a whole burst refused");
  for (int n = 0; n < 1000 && (r.pci.Read(rc::kStatus) >> rtl::kRcStatusUploading & 1); ++n) {
  }  // until its burst is in SDRAM
  Check(r.pci.Read(rc::kUpload) == 0x110, "UPLOAD after a burst: " + Hex(r.pci.Read(rc::kUpload)));
  // Past the SDRAM's last word: that burst goes, the next word is refused.
  r.Takes(rc::kUpload, 0xfffff8, 0xfffff8);
  for (uint32_t i = 0; i < 4; ++i) r.pci.Write(rc::kUploadWindow + 4 * i, 0x01020304u * i);
  Check(!r.TakeProtoErr(), "the SDRAM's last burst refused");
  for (int n = 0; n < 1000 && (r.pci.Read(rc::kStatus) >> rtl::kRcStatusUploading & 1); ++n) {
  }
  r.pci.Write(rc::kUploadWindow, 5);
  Check(r.TakeProtoErr(), "upload data past the SDRAM: not refused");
  // Byte lanes: the bus moves whole words, an address's bits 1:0 name none.
  for (uint32_t lane = 1; lane < 4; ++lane) {
    Check(r.pci.Read(rtl::kRcRegIdAddr + lane) == id, "ID read at byte " + std::to_string(lane));
  }
  // The SRAM window: words of every bit written and read back (the table's
  // words, which the frames' upload writes again).
  for (const uint32_t w : {0xffffffffu, 0u, 0xa5a55a5au, 0x5a5aa5a5u, static_cast<uint32_t>(rng())}) {
    for (uint32_t a = 0; a < 4; ++a) r.pci.Write(rc::kSramWindow + 4 * (a * 0x5555), w ^ a);
    for (uint32_t a = 0; a < 4; ++a) {
      const uint32_t got = r.pci.Read(rc::kSramWindow + 4 * (a * 0x5555));
      Check(got == (w ^ a), "SRAM word " + Hex(a * 0x5555) + " read " + Hex(got) + ", wrote " +
                                Hex(w ^ a));
    }
  }
  Check(!r.TakeProtoErr(), "the SRAM window refused");
  // The read-only and unknown registers, and addresses above the page.
  for (const uint32_t a : {rc::kCycles, rc::kSamples, rc::kMisses, rc::kBursts, rc::kBeats,
                           rc::kWait, static_cast<uint32_t>(rtl::kRcRegIdAddr)}) {
    r.Refuses(a, 0xffffffffu, "read-only " + Hex(a));
  }
  for (uint32_t i = 0x22; i < 0x40; ++i) {
    r.Refuses(4 * i, 0xffffffffu, "unknown register " + Hex(4 * i));
    Check(r.pci.Read(4 * i) == 0, "unknown register " + Hex(4 * i) + " reads not 0");
  }
  for (uint32_t b = 8; b < 17; ++b) {
    const uint32_t a = (1u << b) | rc::kStopAt;
    if (a >= rc::kGopacWindow && a < rc::kGopacWindow + 1024) continue;
    r.Refuses(a, 5, "above the register page " + Hex(a));
    Check(r.pci.Read(a) == 0, Hex(a) + " reads not 0");
  }
  for (uint32_t b = 13; b < 17; ++b) {
    r.pci.Write(rc::kOccWindow + (1u << b), 0xffff);
    Check(r.TakeProtoErr(), "occupancy word with bit " + std::to_string(b) + ": not refused");
  }
  // START of no pixels, of too many, of too many shaded or with the values.
  r.pci.Write(rc::kSize, 0);
  r.Refuses(rc::kStart, 0, "START of 0 pixels");
  r.pci.Write(rc::kSize, 200 | 200u << 16);
  r.Refuses(rc::kStart, 0, "START of 200 x 200");
  r.pci.Write(rc::kShade, 12u << 8 | 1u);
  r.pci.Write(rc::kSize, (rc::kPixelsShaded + 1) | 1u << 16);
  r.Refuses(rc::kStart, 0, "START of RC_PIXELS_SHADED + 1 with the reflectance map");
  r.pci.Write(rc::kShade, 12u << 8 | 1u << 2 | 1u << 4);
  r.pci.Write(rc::kSize, (rc::kPixelsValues + 1) | 1u << 16);
  r.Refuses(rc::kStart, 0, "START of RC_PIXELS_VALUES + 1 with the values");
  // STATUS: each sticky bit's clear (the others stay).
  r.pci.Write(rc::kStatus, 0xffffffffu);
  const uint32_t st = r.pci.Read(rc::kStatus);
  Check((st & (rc::kStatusProtoErr | rc::kStatusDone | rc::kStatusCacheErr |
               rc::kStatusSdramErr | rc::kStatusBusy)) == 0 && (st & rc::kStatusInitDone),
        "STATUS after clearing everything " + Hex(st));
}

// While a frame runs everything is refused, a window read reads 0; WAIT
// waits for the frame's end.
void WhileRunning(Rig& r, const RcFrame& long_frame) {
  for (const auto& [a, w] : long_frame.Words()) r.pci.Write(a, w);
  r.pci.Write(rc::kStart, 0);
  Check((r.pci.Read(rc::kStatus) & rc::kStatusBusy) != 0, "a long frame is not busy");
  for (const auto& [a, w] : long_frame.Words()) {
    r.pci.Write(a, w ^ 0x10);
    Check(r.TakeProtoErr(), "write of " + Hex(a) + " while a frame runs: not refused");
  }
  const uint32_t busy_writes[] = {rc::kStart,     rc::kUpload,          rc::kShade,
                                  rc::kOccWindow, rc::kGopacWindow + 8, rc::kUploadWindow,
                                  rc::kSramWindow + 12};
  for (const uint32_t a : busy_writes) {
    r.pci.Write(a, 8);
    Check(r.TakeProtoErr(), "write of " + Hex(a) + " while a frame runs: not refused");
  }
  Check(r.pci.Read(rc::kImageWindow) == 0, "a window read while a frame runs is not 0");
  Check(r.TakeProtoErr(), "a window read while a frame runs: not refused");
  Check((r.pci.Read(rc::kStatus) & rc::kStatusBusy) != 0, "the long frame ended too soon");
  const uint32_t st = r.pci.Read(rc::kWait);
  Check((st & rc::kStatusDone) && !(st & rc::kStatusBusy), "WAIT " + Hex(st));
  r.pci.Write(rc::kStatus, rc::kStatusDone);
}

}  // namespace

int Run(const std::string& out, int bits, uint32_t seed) {
  std::unique_ptr<sim::Board> board = sim::MakeBoardRcCoverage(bits);
  if (!board) {
    std::fprintf(stderr, "rc_cov_harness: B = %d: no coverage model of the ray-casting core "
                 "(VRC_COVERAGE_WIDTHS)\n", bits);
    return 2;
  }
  sim::Board* b = board.get();
  BoardDevice dev(std::move(board));
  PciDriver pci(dev);
  RcDriver drv(pci);
  drv.Probe(bits);
  Rig rig{pci, drv};
  std::mt19937 rng(seed);
  Registers(rig, bits, rng);
  FrameChecks frames(*b, drv, bits);
  std::fprintf(stderr, "rc_cov_harness: registers done\n");
  WhileRunning(rig, frames.LongFrame());
  frames.Faults();
  std::fprintf(stderr, "rc_cov_harness: faults done\n");
  frames.Sizes();
  std::fprintf(stderr, "rc_cov_harness: sizes done\n");
  failures += frames.failures();
  b->WriteCoverage(out);
  std::printf("rc_cov_harness: B = %d, seed %u: %d frames, %" PRIu64 " samples checked, %" PRIu64
              " clocks, %d failures\n", bits, seed, frames.frames(), frames.samples(),
              b->cycles(), failures);
  return failures == 0 ? 0 : 1;
}

}  // namespace vrc::host

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: rc_cov_harness OUT.dat [BITS]\n");
    return 2;
  }
  const int bits = argc == 3 ? std::atoi(argv[2]) : 12;
  const char* s = std::getenv("VRC_SEED");
  const uint32_t seed = s ? static_cast<uint32_t>(std::strtoul(s, nullptr, 10)) : 1;
  try {
    return vrc::host::Run(argv[1], bits, seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rc_cov_harness: %s\n", e.what());
    return 1;
  }
}
