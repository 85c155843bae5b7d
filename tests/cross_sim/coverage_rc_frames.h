// SPDX-License-Identifier: MIT
// Frames of the ray-casting core's coverage harness
// (tests/cross_sim/coverage_rc_main.cc) on its coverage model, each checked
// against the contract computed here from the frame's own registers: every
// pixel's samples (P = (u_lo + i) U + (v_lo + j) V + k D for k = k_lo ..
// k_hi inside the box, host/core/view.h's ViewGeometry::Point and Inside),
// their trilinear values and table entries in the order the datapath takes
// them (the probe port), the accumulators after each (Datapath::Sample, a
// sample taken only while A < STOP_AT) and so the image, and SAMPLES.
#ifndef VRC_TESTS_CROSS_SIM_COVERAGE_RC_FRAMES_H_
#define VRC_TESTS_CROSS_SIM_COVERAGE_RC_FRAMES_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/core/accum_image.h"
#include "host/core/map_table.h"
#include "host/core/volume.h"
#include "host/driver/rc_driver.h"
#include "sim/board.h"
#include "sim/board_rc.h"

namespace vrc::host {

class FrameChecks {
 public:
  // Uploads its volume, table and an empty occupancy map through `drv`.
  FrameChecks(sim::Board& board, RcDriver& drv, int bits);

  // A frame of the small volume that runs some 10^5 clocks.
  RcFrame LongFrame() const;
  // The fault block on every bit of each register (coverage_rc_main.cc).
  void Faults();
  // Images of 32767 x 1, 1 x 32767, 181 x 181 pixels, a volume 256 long.
  void Sizes();

  int failures() const { return failures_; }
  int frames() const { return frames_; }
  uint64_t samples() const { return samples_; }

 private:
  struct Result {
    AccumImage image;
    uint32_t samples = 0;
    std::vector<sim::RcSample> log;
    bool fired = false;  // the fault was on
  };
  // What the contract says of a frame: a corner of every cache line
  // (16 n + bit of the fault's 128) forced, an entry changed, no sample at
  // all (an occupancy map that skips everything).
  struct Twist {
    int line_bit = -1;
    bool line_set = false;
    std::function<uint32_t(uint32_t)> entry;
    bool none = false;
  };

  Result Render(const RcFrame& f, const sim::Fault* fault);
  // Checks `got` against the contract for `f` (with `t`); `what` names it.
  void Expect(const RcFrame& f, const Result& got, const Twist& t, const std::string& what);
  void Same(const Result& a, const Result& b, const std::string& what);
  void Check(bool ok, const std::string& what);
  // A fault on from the frame's start, checked against the contract for
  // `twin` (the frame as the fault makes it) and, when `write_twin`, against
  // the board rendering `twin` itself without a fault.
  void FaultCase(const sim::Fault& fault, const RcFrame& twin, const Twist& t, bool write_twin);

  sim::Board& board_;
  RcDriver& drv_;
  int bits_;
  Volume vol_;
  MapTable map_;
  RcFrame base_;
  int failures_ = 0, frames_ = 0;
  uint64_t samples_ = 0;
};

}  // namespace vrc::host

#endif  // VRC_TESTS_CROSS_SIM_COVERAGE_RC_FRAMES_H_
