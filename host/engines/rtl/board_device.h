// SPDX-License-Identifier: MIT
// The simulated board (sim/board.h) as a PCI target, what the rtl engine's
// cores (single, interleaved, improved) hand the PCI driver, and as a board of the
// hardware render loop (host/engines/hardware/render_loop.h): the device and
// the model's waveform, fault and coverage. Only the rtl engine includes it.
#ifndef VRC_HOST_ENGINES_RTL_BOARD_DEVICE_H_
#define VRC_HOST_ENGINES_RTL_BOARD_DEVICE_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "host/driver/pci_driver.h"
#include "host/engines/engine_options.h"
#include "host/engines/hardware/render_loop.h"
#include "sim/board.h"

namespace vrc::host {

class BoardDevice final : public PciDevice {
 public:
  explicit BoardDevice(std::unique_ptr<sim::Board> board)
      : board_(std::move(board)) {}
  void Write32(uint32_t offset, uint32_t data) override {
    board_->Write(offset, data);
  }
  uint32_t Read32(uint32_t offset) override { return board_->Read(offset); }
  void WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                       ptrdiff_t stride) override {
    board_->WriteVoxels(offset, data, n, stride);
  }
  void WriteBlock32(uint32_t offset, const uint32_t* data, size_t n) override {
    board_->WriteBlock(offset, data, n);
  }
  uint64_t cycles() const override { return board_->cycles(); }
  sim::Board& board() { return *board_; }
  const sim::Board& board() const { return *board_; }

 private:
  std::unique_ptr<sim::Board> board_;
};

inline sim::Fault ToSimFault(const FaultSpec& f) {
  sim::Fault s;
  switch (f.reg) {
    case 'a': s.reg = sim::Fault::kA; break;
    case 'r': s.reg = sim::Fault::kR; break;
    case 'g': s.reg = sim::Fault::kG; break;
    case 'd': s.reg = sim::Fault::kFd; break;
    case 's': s.reg = sim::Fault::kFs; break;
    case 'o': s.reg = sim::Fault::kAlphaShaded; break;
    case 'c': s.reg = sim::Fault::kRedShaded; break;
    case 'm': s.reg = sim::Fault::kM; break;
    case 'T': s.reg = sim::Fault::kStop; break;
    case 'U': s.reg = sim::Fault::kBasis; break;
    case 'K': s.reg = sim::Fault::kRange; break;
    case 'O': s.reg = sim::Fault::kOcc; break;
    case 'L': s.reg = sim::Fault::kLine; break;
    case 'E': s.reg = sim::Fault::kEntry; break;
    default: s.reg = sim::Fault::kB; break;
  }
  s.kind = f.kind == FaultSpec::Kind::kFlip     ? sim::Fault::kFlip
           : f.kind == FaultSpec::Kind::kStuck0 ? sim::Fault::kStuck0
                                                : sim::Fault::kStuck1;
  s.bit = f.bit;
  s.sample = f.sample;
  s.at_start = f.at_start;
  return s;
}

// The model flavour a render with `options` runs on: coverage, checked (a
// trace, a fault or --checked) or render.
inline sim::ModelFlavour FlavourFor(const RtlOptions& options) {
  return !options.coverage_path.empty() ? sim::ModelFlavour::kCoverage
         : UsesCheckedModel(options)    ? sim::ModelFlavour::kChecked
                                        : sim::ModelFlavour::kRender;
}

// A Verilated board as a board of the render loop.
class RtlBoard final : public BoardUnit, public BoardProbes {
 public:
  explicit RtlBoard(std::unique_ptr<sim::Board> board) : dev_(std::move(board)) {}
  PciDevice& device() override { return dev_; }
  BoardProbes* probes() override { return this; }

  void OpenTrace(const std::string& fst_path) override { board().OpenTrace(fst_path); }
  void SetTraceGate(bool on) override { board().SetTraceGate(on); }
  void CloseTrace() override { board().CloseTrace(); }
  void InjectFault(const FaultSpec& f) override {
    sim::Fault s = ToSimFault(f);
    s.sample += board().samples();
    board().InjectFault(s);
  }
  uint64_t samples() const override { return board().samples(); }
  bool fault_fired() const override { return board().fault_fired(); }
  uint64_t fault_cycle() const override { return board().fault_cycle(); }
  void WriteCoverage(const std::string& path) override { board().WriteCoverage(path); }

 private:
  sim::Board& board() { return dev_.board(); }
  const sim::Board& board() const { return dev_.board(); }
  BoardDevice dev_;
};

// The unit of a fresh `board`, or null when there is none.
inline std::unique_ptr<BoardUnit> MakeRtlBoard(std::unique_ptr<sim::Board> board) {
  if (!board) return nullptr;
  return std::make_unique<RtlBoard>(std::move(board));
}

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_RTL_BOARD_DEVICE_H_
