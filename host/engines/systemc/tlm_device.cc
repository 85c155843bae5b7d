// SPDX-License-Identifier: MIT
#include "host/engines/systemc/tlm_device.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vrc::host {

using sc_core::sc_time;
using sc_core::SC_SEC;

TlmDevice::TlmDevice(tlm::tlm_initiator_socket<>& socket, const BusTiming& timing,
                     const sim::ScBoard& board, bool dma)
    : socket_(socket),
      t_(timing),
      board_(board),
      dma_(dma),
      write_host_(timing.host.write_overhead_s, SC_SEC),
      read_host_(timing.host.read_overhead_s, SC_SEC),
      burst_host_(timing.host.burst_overhead_s, SC_SEC),
      write_bus_(timing.pci.SingleWriteSeconds(), SC_SEC),
      read_bus_(timing.pci.SingleReadSeconds(), SC_SEC) {
  qk_.reset();
  gp_.set_byte_enable_ptr(nullptr);
  gp_.set_dmi_allowed(false);
}

sc_time TlmDevice::Now() const { return sc_core::sc_time_stamp() + qk_.get_local_time(); }

uint64_t TlmDevice::cycles() const { return board_.cycles(); }

void TlmDevice::Write32(uint32_t offset, uint32_t data) {
  Transact(tlm::TLM_WRITE_COMMAND, offset, &data, 1, write_bus_, write_host_);
}

uint32_t TlmDevice::Read32(uint32_t offset) {
  uint32_t v = 0;
  Transact(tlm::TLM_READ_COMMAND, offset, &v, 1, read_bus_, read_host_);
  return v;
}

void TlmDevice::WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                                ptrdiff_t stride) {
  for (size_t i = 0; i < n; ++i, data += stride) {
    uint32_t v = *data;
    Transact(tlm::TLM_WRITE_COMMAND, offset, &v, 1, write_bus_, write_host_ + voxel_host_);
  }
}

void TlmDevice::WriteBlock32(uint32_t offset, const uint32_t* data, size_t n) {
  // A write's data is only read by the target.
  if (dma_) return Bursts(tlm::TLM_WRITE_COMMAND, offset, const_cast<uint32_t*>(data), n);
  PciDevice::WriteBlock32(offset, data, n);
}

void TlmDevice::ReadBlock32(uint32_t offset, uint32_t* data, size_t n) {
  if (dma_) return Bursts(tlm::TLM_READ_COMMAND, offset, data, n);
  PciDevice::ReadBlock32(offset, data, n);
}

void TlmDevice::Bursts(tlm::tlm_command cmd, uint32_t offset, uint32_t* data, size_t n) {
  const size_t max = static_cast<size_t>(t_.pci.max_burst_words);
  for (size_t i = 0; i < n; i += max) {
    const unsigned k = static_cast<unsigned>(std::min(max, n - i));
    Transact(cmd, offset + 4 * static_cast<uint32_t>(i), data + i, k,
             sc_time(t_.pci.BurstSeconds(k), SC_SEC), burst_host_);
  }
}

void TlmDevice::Transact(tlm::tlm_command cmd, uint32_t addr, uint32_t* data, unsigned words,
                         const sc_time& bus, const sc_time& host) {
  const sc_time now = Now();
  const sc_time earliest = next_ ? *next_ : now + host;
  next_.reset();
  const sc_time start = earliest > now ? earliest : now;
  const sc_time stamp = sc_core::sc_time_stamp();
  sc_time delay = start - stamp;
  gp_.set_command(cmd);
  gp_.set_address(addr);
  gp_.set_data_ptr(reinterpret_cast<unsigned char*>(data));
  gp_.set_data_length(words * 4);
  gp_.set_streaming_width(words * 4);
  gp_.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket_->b_transport(gp_, delay);
  if (gp_.is_response_error()) {
    throw std::runtime_error("systemc board: " + gp_.get_response_string() +
                             " at address " + std::to_string(addr));
  }
  const sc_time board_end = stamp + delay;
  const sc_time bus_end = start + bus;
  const sc_time end = board_end > bus_end ? board_end : bus_end;
  qk_.set(end - stamp);
  if (qk_.need_sync()) qk_.sync();
}

}  // namespace vrc::host
