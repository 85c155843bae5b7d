// SPDX-License-Identifier: MIT
// The board behind a TLM-2.0 initiator socket as the PCI driver's device
// (host/driver/pci_driver.h PciDevice), each transaction charged with the
// bus timing model (host/driver/bus_timing.h): the one driver, PciDriver,
// counts the words and builds the operations; this device gives them time.
//
// Loosely timed, with a quantum keeper: a transaction starts when the host
// can issue it (its CPU overhead after the previous one: a programmed
// single write or read, or setting up a DMA burst; or when a host model says
// so, StartNextAt) and ends when both the PCI cycles and the board's own
// side (the delay its b_transport annotates: RTL clocks, wait states
// included) are over. One transaction of n words at incrementing addresses
// is a burst when n > 1.
#ifndef VRC_HOST_ENGINES_SYSTEMC_TLM_DEVICE_H_
#define VRC_HOST_ENGINES_SYSTEMC_TLM_DEVICE_H_

#include <cstddef>
#include <cstdint>
#include <optional>

#include <systemc>
#include <tlm>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "host/driver/bus_timing.h"
#include "host/driver/pci_driver.h"
#include "sim/systemc/sc_board.h"

namespace vrc::host {

class TlmDevice final : public PciDevice {
 public:
  // `dma`: the board takes DMA bursts (the improved one): a block is bursts
  // of up to pci.max_burst_words words, each set up by the host after the
  // previous transaction. Otherwise (the 1998 board, programmed I/O only) a
  // block is single transfers. `timing` and `board` must outlive the device.
  TlmDevice(tlm::tlm_initiator_socket<>& socket, const BusTiming& timing,
            const sim::ScBoard& board, bool dma);

  void Write32(uint32_t offset, uint32_t data) override;
  uint32_t Read32(uint32_t offset) override;
  // Single writes, each after the host's voxel time (set_voxel_host).
  void WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                       ptrdiff_t stride) override;
  void WriteBlock32(uint32_t offset, const uint32_t* data, size_t n) override;
  void ReadBlock32(uint32_t offset, uint32_t* data, size_t n) override;
  uint64_t cycles() const override;

  // The host's time: the end of the last transaction.
  sc_core::sc_time Now() const;
  // The host's time before each voxel write (gathering a strided ray).
  void set_voxel_host(const sc_core::sc_time& t) { voxel_host_ = t; }
  // The next transaction starts no earlier than `t`, in place of the host's
  // overhead after the last one (a host model that overlaps its CPU with
  // the DMA: the improved board's sender).
  void StartNextAt(const sc_core::sc_time& t) { next_ = t; }
  const BusTiming& timing() const { return t_; }
  // The kernel's time catches up with the host's (the quantum keeper's
  // local time, up to a quantum ahead, is not lost with the device).
  void Sync() { qk_.sync(); }

 private:
  // Issues one transaction of `words` words at `addr`; `bus` is its PCI
  // time, `host` the host's time before it unless StartNextAt said when.
  void Transact(tlm::tlm_command cmd, uint32_t addr, uint32_t* data, unsigned words,
                const sc_core::sc_time& bus, const sc_core::sc_time& host);
  // A DMA block: bursts of at most max_burst_words words.
  void Bursts(tlm::tlm_command cmd, uint32_t offset, uint32_t* data, size_t n);

  tlm::tlm_initiator_socket<>& socket_;
  const BusTiming& t_;
  const sim::ScBoard& board_;
  const bool dma_;
  const sc_core::sc_time write_host_, read_host_, burst_host_, write_bus_, read_bus_;
  sc_core::sc_time voxel_host_ = sc_core::SC_ZERO_TIME;
  std::optional<sc_core::sc_time> next_;
  tlm_utils::tlm_quantumkeeper qk_;
  tlm::tlm_generic_payload gp_;
};

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_SYSTEMC_TLM_DEVICE_H_
