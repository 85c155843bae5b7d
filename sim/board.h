// SPDX-License-Identifier: MIT
// The simulated coprocessor board: a Verilated vrc_top, its four SRAM chips
// and its clock. Turns 32-bit bus reads and writes into pin activity on the
// model's local bus (the side of the PCI bridge the FPGA sees) and counts the
// clock cycles they take.
#ifndef VRC_SIM_BOARD_H_
#define VRC_SIM_BOARD_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/sram.h"

namespace vrc::sim {

// A single-bit fault in one of the datapath's four accumulator registers,
// for testing the checkers: `flip` inverts the bit once, `stuck0`/`stuck1`
// hold it from then on (a clear does not repair it). It strikes right after
// the voxel write number `sample` (counted from 0 over every voxel write the
// board accepts, see Board::samples()) has been composited.
//
// The improved core (sim/board_imp.h) has more registers: its shading
// stage's Fd, Fs (the reflectance entry of the sample's direction), a' (the
// opacity times the gradient-opacity factor Fg) and R' (the shaded red),
// 8 bits each, loaded as the sample's HI clock ends; and MIP's / MinIP's m
// (16 bits), updated by each sample. Those take flips only (the RTL's port
// is an XOR).
struct Fault {
  // kStop .. kEntry: the ray-casting core's (sim/board_rc.h).
  enum Reg { kA = 0, kR = 1, kG = 2, kB = 3, kFd = 4, kFs = 5, kAlphaShaded = 6,
             kRedShaded = 7, kM = 8, kStop = 9, kBasis = 10, kRange = 11, kOcc = 12,
             kLine = 13, kEntry = 14 };
  enum Kind { kFlip = 0, kStuck0 = 1, kStuck1 = 2 };
  Reg reg = kA;
  Kind kind = kFlip;
  int bit = 0;
  uint64_t sample = 0;
  // The ray-casting board's (sim/board_rc.h): on from the moment it is
  // armed, before any sample; sample is then ignored.
  bool at_start = false;
};

// The accumulators {A, Cr, Cg, Cb} the software engine expects after a
// sample (Board::ExpectNext).
struct Expected {
  uint32_t a = 0, r = 0, g = 0, b = 0;
};

// A trace's time is the Verilated context's, which the board advances by
// one a half clock (VerilatedContext::timeInc); the checked models are
// Verilated with a time unit of 1 ns (sim/CMakeLists.txt). Cycle n (the
// clock after which cycles() is n) has its falling edge at 2n - 1 ns and
// its rising edge at 2n ns.
inline constexpr uint64_t kTraceTimePerCycle = 2;
inline constexpr const char* kTraceTimeUnit = "ns";
// A voxel write is composited at the second rising edge after the one
// that accepted it (docs/REGISTERS.md).
inline constexpr uint64_t kCompositeCycles = 2;

// The two builds of every Verilated model (sim/CMakeLists.txt). kChecked
// has the RTL's assertions (VRC_ASSERT), FST tracing and the simulation-only
// fault and expect ports (VRC_FAULT, VRC_EXPECT): the tests, traces and
// fault injection use it.
// kRender is built with --no-assert and neither: the same registers clock
// for clock (tests/sim), for renders that want speed. kCoverage (`vrc
// regress --coverage`, built for VRC_COVERAGE_WIDTHS only) has the
// assertions and Verilator's line, toggle and functional (rtl/ VRC_FUNC_COVER)
// coverage, neither trace nor fault port.
enum class ModelFlavour { kChecked, kRender, kCoverage };

class Board {
 public:
  // Chips in board order: bank A (a, R), bank B (G, B).
  enum Chip { kChipA = 0, kChipR = 1, kChipG = 2, kChipB = 3 };

  virtual ~Board() = default;

  virtual int bits() const = 0;
  virtual ModelFlavour flavour() const = 0;
  // Asserts rst_ni for two clocks; the SRAM keeps its contents.
  virtual void Reset() = 0;
  // One bus transfer each: strobe held until ready, then released.
  virtual void Write(uint32_t addr, uint32_t data) = 0;
  virtual uint32_t Read(uint32_t addr) = 0;
  // n writes of voxels[i * stride] to `addr`, one after the other: the inner
  // loop of a render, kept inside the model's own type so it costs no
  // virtual call per clock.
  virtual void WriteVoxels(uint32_t addr, const uint16_t* voxels, size_t n,
                           ptrdiff_t stride) = 0;
  // n writes of words[i] to addr + 4 i, one after the other (a burst into
  // the SRAM window: the table upload). The same transfers as n Writes.
  virtual void WriteBlock(uint32_t addr, const uint32_t* words, size_t n) {
    for (size_t i = 0; i < n; ++i) Write(addr + 4 * static_cast<uint32_t>(i), words[i]);
  }
  // Clock cycles since construction.
  virtual uint64_t cycles() const = 0;

  // FST waveform of every pin and register from now on (the path's extension
  // must be .fst: only FST tracing is compiled in, and only into the checked
  // flavour). Throws std::invalid_argument otherwise, std::runtime_error if
  // it cannot open.
  virtual void OpenTrace(const std::string& path) = 0;
  virtual void CloseTrace() = 0;
  virtual bool tracing() const = 0;

  // While off, an open trace records nothing (the waveform skips the
  // time); on by default.
  virtual void SetTraceGate(bool on) = 0;

  // Voxel writes accepted since construction (the fault's sample counter).
  virtual uint64_t samples() const = 0;
  // Arms `f` (replacing any armed one); f.bit must be below bits(). Only
  // the checked flavour has the fault port: the render one throws
  // std::invalid_argument.
  virtual void InjectFault(const Fault& f) = 0;
  // The single core's checked flavour has simulation-only expect ports
  // (rtl/vrc_top.sv under VRC_EXPECT) that the RTL ignores and a waveform
  // shows: ExpectNext(e) puts `e` on them right after the rising edge that
  // composites the next voxel write accepted (kCompositeCycles after it),
  // the edge at which the accumulator registers take that sample, and
  // marks them valid; the model's expect_miss_o is high while valid ports
  // and registers differ. One sample at a time: the next call after that
  // write. Other flavours and cores throw std::invalid_argument.
  virtual bool has_expect_port() const { return false; }
  virtual void ExpectNext(const Expected& e) {
    (void)e;
    throw std::invalid_argument(
        "board: this model has no expect port (use the single core's checked flavour)");
  }

  // Whether the armed fault has struck, and the cycle it first did.
  virtual bool fault_fired() const = 0;
  virtual uint64_t fault_cycle() const = 0;

  virtual SramChip& chip(Chip c) = 0;

  // Writes the coverage counts of this board's model since it was made
  // (Verilator's coverage file, for verilator_coverage) to `path`. Only the
  // coverage flavour has them: the others throw std::invalid_argument.
  virtual void WriteCoverage(const std::string& path) {
    throw std::invalid_argument("coverage " + path +
                                ": this model flavour has no coverage (use the coverage flavour)");
  }
};

// Widths B with a model built into this binary (CMake's VRC_RTL_WIDTHS).
std::vector<int> BuiltWidths();
// Widths with a coverage model (CMake's VRC_COVERAGE_WIDTHS; none when
// VRC_REGRESS_COVERAGE is off).
std::vector<int> CoverageWidths();
// A board with the model of width `bits`, or nullptr when none is built.
std::unique_ptr<Board> MakeBoard(int bits,
                                 ModelFlavour flavour = ModelFlavour::kChecked);
// "checked", "render" or "coverage".
const char* FlavourName(ModelFlavour flavour);

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_H_
