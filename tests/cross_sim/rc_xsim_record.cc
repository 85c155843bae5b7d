// SPDX-License-Identifier: MIT
// The Verilator half of the ray-casting core's cross-simulation
// (scripts/rc_cross_sim.sh, tests/cross_sim/vrc_rc_top_tb.sv): one frame of
// a 16^3 volume at an oblique view rendered by the whole core (vrc_rc_top
// with its SDRAM controller) on the Verilated board (sim/board_rc.h: the
// SDRAM chip model and its checker, the SRAM chips), the driver's bus
// accesses written one a line as they reach the board:
//
//   W ADDR DATA   a write (hex)
//   R ADDR DATA   a read and the word the Verilated core answered (hex)
//   E CYCLES      the board's clocks from its reset to the last access
//
// Icarus replays the file into the same RTL with behavioural SDRAM and SRAM
// models and compares every read, the image words among them, and the
// clock count. The volume, table and view are fixed (no seed): blobs, a
// ramp of opacities with a transparent bottom, skipping on, nearest
// rounding, so the frame crosses empty blocks, stops rays early and
// reads every corner case of the voxel cache.
//
// Usage: rc_xsim_record OUT_FILE [BITS (default 12)]
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/volume_layout.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/board_device.h"
#include "sim/board_rc.h"

namespace vrc::host {
namespace {

// The board as the driver sees it, every access also written to `out`.
class RecordingDevice final : public PciDevice {
 public:
  RecordingDevice(std::unique_ptr<sim::Board> board, std::FILE* out)
      : dev_(std::move(board)), out_(out) {}
  void Write32(uint32_t offset, uint32_t data) override {
    dev_.Write32(offset, data);
    std::fprintf(out_, "W %05x %08x\n", offset, data);
  }
  uint32_t Read32(uint32_t offset) override {
    const uint32_t data = dev_.Read32(offset);
    std::fprintf(out_, "R %05x %08x\n", offset, data);
    return data;
  }
  // As sim::BoardRc moves them: one write a voxel, the voxel in bits 15:0.
  void WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                       ptrdiff_t stride) override {
    for (size_t i = 0; i < n; ++i, data += stride) Write32(offset, *data);
  }
  uint64_t cycles() const override { return dev_.cycles(); }

 private:
  BoardDevice dev_;
  std::FILE* out_;
};

// Two blobs and a shell in 16^3, values over the whole range of `bits`.
Volume Blobs(int bits) {
  Volume v(16, 16, 16, bits);
  const double top = v.max_value();
  for (uint32_t z = 0; z < 16; ++z) {
    for (uint32_t y = 0; y < 16; ++y) {
      for (uint32_t x = 0; x < 16; ++x) {
        const double d1 = std::hypot(std::hypot(x - 5.0, y - 6.0), z - 9.0);
        const double d2 = std::hypot(std::hypot(x - 11.0, y - 10.0), z - 4.0);
        double f = std::max(1.0 - d1 / 4.5, 1.0 - d2 / 3.5);
        f = std::max(f, 0.0);
        // A fine texture where there is matter: distinct corners everywhere.
        if (f > 0) f = std::min(1.0, f + ((x * 7 + y * 13 + z * 29) % 17) / 64.0);
        v.at(x, y, z) = static_cast<uint16_t>(f * top);
      }
    }
  }
  return v;
}

MapTable Ramp(int bits) {
  MapTable m(bits);
  const uint32_t n = static_cast<uint32_t>(m.size());
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t a = i < n / 8 ? 0 : 40 + (i * 88) / n;  // 0, then 51 .. 128
    m.set_entry(i, PackEntry((i * 255) / n, 255 - (i * 255) / n, (i * 97) % 256, a));
  }
  return m;
}

int Run(const char* path, int bits) {
  std::unique_ptr<sim::Board> board = sim::MakeBoardRc(bits);
  if (!board) {
    std::fprintf(stderr, "rc_xsim_record: --bits %d: no ray-casting model of that width built\n",
                 bits);
    return 2;
  }
  std::FILE* out = std::fopen(path, "w");
  if (!out) {
    std::fprintf(stderr, "rc_xsim_record: %s: cannot write\n", path);
    return 1;
  }
  const Volume vol = Blobs(bits);
  const MapTable map = Ramp(bits);
  RenderParams p;
  p.view = BasisFromAngles(35, 25);
  p.datapath = Datapath{bits, Rounding::kNearest};
  p.skip = true;
  p = Validate(vol, map, p);
  const ViewSetup view = MakeViewSetup(vol, map, p);
  const RcFrame frame = MakeRcFrame(*view.geo, vol.dims(), p.datapath, p.skip, StopRule(p).at);
  std::vector<uint16_t> occ(rc::kOccWords, 0);
  if (view.skip) occ = OccupancyWords(*view.skip, rc::kOccBits);

  RecordingDevice dev(std::move(board), out);
  PciDriver pci(dev);
  RcDriver drv(pci);
  drv.Probe(bits);
  // First what the board must refuse (STATUS.PROTO_ERR, nothing changed),
  // each followed by a read of STATUS and its clear: an unaligned UPLOAD,
  // upload data without an address, an upload past the SDRAM, read-only and
  // unknown registers, writes while a frame (64 x 64 rays of the reset
  // registers) runs, a window read then, a START of too many pixels. The
  // replay compares every STATUS word, so the checks of vrc_rc_regs are
  // cross-simulated too; they come first so that a replay of a core that
  // differs there stops early (scripts/mutate.py's rc_top_xsim).
  int refused = 0;
  const auto refused_here = [&] {
    refused += (pci.Read(rc::kStatus) & rc::kStatusProtoErr) != 0;
    pci.Write(rc::kStatus, rc::kStatusProtoErr);
  };
  const uint32_t junk[8] = {0xffffffff, 0x12345678, 0xffffffff, 0x9abcdef0,
                            0xffffffff, 0x0f0f0f0f, 0xffffffff, 0xf0f0f0f0};
  pci.Write(rc::kUpload, 4);
  refused_here();
  pci.WriteBlock(rc::kUploadWindow, junk, 8);
  refused_here();
  pci.Write(rc::kUpload, (1u << 24) - 8);
  pci.WriteBlock(rc::kUploadWindow, junk, 4);
  pci.Read(rc::kStatus);
  pci.WriteBlock(rc::kUploadWindow, junk, 4);
  refused_here();
  pci.Write(rc::kCycles, 5);
  refused_here();
  pci.Write(0x1000, 5);
  refused_here();
  pci.Write(rc::kSize, 64 | 64u << 16);
  pci.Write(rc::kStart, 0);
  const bool busy = (pci.Read(rc::kStatus) & rc::kStatusBusy) != 0;
  pci.Write(rc::kSramWindow + 4 * 3, 0x7fffffff);
  refused_here();
  pci.Write(rc::kUx, 1234);
  refused_here();
  pci.Write(rc::kOccWindow, 0xffff);
  refused_here();
  pci.Write(rc::kStart, 0);
  refused_here();
  pci.Read(rc::kImageWindow);
  refused_here();
  const bool still_busy = (pci.Read(rc::kStatus) & rc::kStatusBusy) != 0;
  pci.Read(rc::kWait);
  pci.Write(rc::kStatus, rc::kStatusDone);
  pci.Read(rc::kUx);
  pci.Read(rc::kSize);
  pci.Write(rc::kSize, 200 | 200u << 16);
  pci.Write(rc::kStart, 0);
  refused_here();
  drv.UploadVolume(vol);
  drv.UploadTable(map);
  drv.UploadOccupancy(occ);
  drv.WriteFrame(frame);
  drv.Run();
  const AccumImage img = drv.ReadImage(frame, bits);
  const uint32_t samples = pci.Read(rc::kSamples);

  std::fprintf(out, "E %" PRIu64 "\n", dev.cycles());
  const bool ok = std::fclose(out) == 0;
  std::printf("rc_xsim_record: B = %d, %ux%u pixels, %u samples, %" PRIu64 " clocks -> %s\n",
              bits, frame.width, frame.height, samples, dev.cycles(), path);
  if (!ok) {
    std::fprintf(stderr, "rc_xsim_record: %s: write failed\n", path);
    return 1;
  }
  if (samples == 0 || img.data.empty() || refused != 11 || !busy || !still_busy) {
    std::fprintf(stderr, "rc_xsim_record: the Verilated core: %u samples, %d of 11 refusals "
                 "flagged, busy %d %d\n", samples, refused, busy, still_busy);
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace vrc::host

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: rc_xsim_record OUT_FILE [BITS]\n");
    return 2;
  }
  const int bits = argc == 3 ? std::atoi(argv[2]) : 12;
  try {
    return vrc::host::Run(argv[1], bits);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rc_xsim_record: %s\n", e.what());
    return 1;
  }
}
