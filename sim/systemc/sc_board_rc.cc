// SPDX-License-Identifier: MIT
#include "sim/systemc/sc_board_rc.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "rtl/vrc_rc_pkg.h"
#include "sim/board_rc.h"

namespace vrc::sim {

namespace {
constexpr uint32_t kBusy = 1u << rtl::kRcStatusBusy;
}  // namespace

ScBoardRc::ScBoardRc(const sc_core::sc_module_name& name, int bits, double clock_hz)
    : ScBoard(name, clock_hz), bits_(bits) {}

Board& ScBoardRc::board() {
  if (!board_) {
    board_ = MakeBoardRc(bits_);
    if (!board_) {
      throw std::runtime_error(std::string(name()) + ": no ray-casting model of width " +
                               std::to_string(bits_));
    }
  }
  return *board_;
}

void ScBoardRc::Reset() {
  running_ = false;
  if (board_) board_->Reset();
}

uint64_t ScBoardRc::cycles() const { return board_ ? board_->cycles() : 0; }

SramBank& ScBoardRc::bank_a() {
  throw std::invalid_argument(std::string(name()) + ": the SRAM is board().chip()'s");
}
SramBank& ScBoardRc::bank_b() { return bank_a(); }

void ScBoardRc::CatchUp(uint64_t until, uint64_t period_ticks) {
  Board& b = board();
  while (running_ && board_ticks_ + period_ticks <= until) {
    const uint64_t c0 = b.cycles();
    const uint32_t status = b.Read(rtl::kRcRegStatusAddr);
    catch_up_ += b.cycles() - c0;
    board_ticks_ += (b.cycles() - c0) * period_ticks;
    if (!(status & kBusy)) running_ = false;
  }
}

void ScBoardRc::Transport(tlm::tlm_generic_payload& t, sc_core::sc_time& delay) {
  const unsigned len = t.get_data_length();
  if (t.get_byte_enable_ptr() != nullptr || t.get_streaming_width() < len) {
    t.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    return;
  }
  if (len == 0 || len % 4 != 0 || t.get_address() % 4 != 0 ||
      t.get_address() + len > (uint64_t{1} << 20)) {
    t.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  if (!t.is_write() && !t.is_read()) {
    t.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    return;
  }
  Board& b = board();
  const uint64_t period_ticks = period().value();
  const uint64_t start = (sc_core::sc_time_stamp() + delay).value();
  CatchUp(start, period_ticks);
  if (board_ticks_ < start) board_ticks_ = start;
  const uint64_t begin_cycles = b.cycles();
  const uint32_t addr = static_cast<uint32_t>(t.get_address());
  unsigned char* data = t.get_data_ptr();
  for (unsigned i = 0; i < len / 4; ++i) {
    const uint32_t a = addr + 4 * i;
    uint32_t w = 0;
    if (t.is_write()) {
      std::memcpy(&w, data + 4 * i, 4);
      b.Write(a, w);
      if (a == rtl::kRcRegStartAddr) running_ = true;
    } else {
      w = b.Read(a);
      std::memcpy(data + 4 * i, &w, 4);
      if (a == rtl::kRcRegWaitAddr || (a == rtl::kRcRegStatusAddr && !(w & kBusy))) {
        running_ = false;
      }
    }
  }
  board_ticks_ += (b.cycles() - begin_cycles) * period_ticks;
  delay += sc_core::sc_time::from_value(board_ticks_ - start);
  t.set_response_status(tlm::TLM_OK_RESPONSE);
}

std::vector<int> ScBuiltRcWidths() { return BuiltRcWidths(); }

std::unique_ptr<ScBoard> MakeScBoardRc(int bits, const std::string& name, double clock_hz) {
  const std::vector<int> w = BuiltRcWidths();
  if (std::find(w.begin(), w.end(), bits) == w.end()) return nullptr;
  return std::make_unique<ScBoardRc>(name.c_str(), bits, clock_hz);
}

}  // namespace vrc::sim
