// SPDX-License-Identifier: MIT
// The systemc engine's PCI device (host/engines/systemc/tlm_device.h) on a
// board that records every transaction and answers at once: what the one
// PCI driver's operations become on the bus (single transfers, or bursts of
// at most 64 words on a DMA board) and the time each is charged with (the
// host's overhead before it, its PCI cycles), figure for figure.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <functional>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "host/driver/bus_timing.h"
#include "host/driver/pci_driver.h"
#include "host/engines/systemc/tlm_device.h"
#include "sim/systemc/sc_board.h"

namespace vrc::host {
namespace {

using sc_core::sc_time;
using sc_core::SC_SEC;

// One transaction as the board saw it.
struct Seen {
  bool write = false;
  uint32_t addr = 0;
  std::vector<uint32_t> words;
  sc_time start;
};

// A board that takes any transaction without delay and records it; a read
// returns each word's own address.
class RecordingBoard final : public sim::ScBoard {
 public:
  explicit RecordingBoard(const sc_core::sc_module_name& n) : ScBoard(n, 100e6 / 3) {}
  sim::BoardOrg org() const override { return sim::BoardOrg::kImproved; }
  int bits() const override { return 12; }
  void Reset() override {}
  uint64_t cycles() const override { return seen.size(); }
  sim::SramBank& bank_a() override { return bank_; }
  sim::SramBank& bank_b() override { return bank_; }
  std::vector<Seen> seen;

 protected:
  void Transport(tlm::tlm_generic_payload& t, sc_time& delay) override {
    Seen s;
    s.write = t.is_write();
    s.addr = static_cast<uint32_t>(t.get_address());
    s.start = sc_core::sc_time_stamp() + delay;
    uint32_t* data = reinterpret_cast<uint32_t*>(t.get_data_ptr());
    for (unsigned i = 0; i < t.get_data_length() / 4; ++i) {
      if (!s.write) data[i] = s.addr + 4 * i;
      s.words.push_back(data[i]);
    }
    seen.push_back(s);
    t.set_response_status(tlm::TLM_OK_RESPONSE);
  }

 private:
  sim::SramBank bank_;
};

class Host : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<Host> socket;
  RecordingBoard board;
  std::function<void()> body;

  SC_HAS_PROCESS(Host);
  explicit Host(const sc_core::sc_module_name& n) : sc_module(n), socket("socket"), board("board") {
    socket.bind(board.pci);
    SC_THREAD(Run);
  }

 private:
  void Run() { body(); }
};

TEST(TlmDevice, DriverOperationsBecomeTheseTransactionsAtTheseTimes) {
  setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", 1);
  Host host("host");
  const BusTiming t = BusTiming::Paper1998();
  const sc_time write_host(t.host.write_overhead_s, SC_SEC);
  const sc_time read_host(t.host.read_overhead_s, SC_SEC);
  const sc_time burst_host(t.host.burst_overhead_s, SC_SEC);
  const sc_time write_bus(t.pci.SingleWriteSeconds(), SC_SEC);
  const sc_time read_bus(t.pci.SingleReadSeconds(), SC_SEC);
  const auto burst = [&](unsigned k) { return sc_time(t.pci.BurstSeconds(k), SC_SEC); };
  std::vector<Seen>& seen = host.board.seen;
  host.body = [&] {
    // The improved board: a block is bursts of at most 64 words, each set
    // up by the host after the one before has ended.
    TlmDevice dma(host.socket, t, host.board, true);
    PciDriver drv(dma);
    std::vector<uint32_t> words(150);
    for (uint32_t i = 0; i < 150; ++i) words[i] = 1000 + i;
    const sc_time t0 = dma.Now();
    drv.WriteBlock(0x40000, words.data(), words.size());
    ASSERT_EQ(seen.size(), 3u);
    const unsigned sizes[] = {64, 64, 22};
    sc_time at = t0;
    for (int b = 0; b < 3; ++b) {
      EXPECT_TRUE(seen[b].write);
      EXPECT_EQ(seen[b].addr, 0x40000u + 4 * 64 * b);
      ASSERT_EQ(seen[b].words.size(), sizes[b]);
      EXPECT_EQ(seen[b].words.front(), 1000u + 64 * b);
      EXPECT_EQ(seen[b].start, at + burst_host) << "burst " << b;
      at = at + burst_host + burst(sizes[b]);
    }
    EXPECT_EQ(dma.Now(), at);
    EXPECT_EQ(drv.bus_writes(), 150u);
    std::vector<uint32_t> image(70);
    drv.ReadBlock(0xc0000, image.data(), image.size());
    ASSERT_EQ(seen.size(), 5u);
    EXPECT_EQ(seen[3].words.size(), 64u);
    EXPECT_EQ(seen[4].addr, 0xc0000u + 4 * 64);
    EXPECT_EQ(seen[4].words.size(), 6u);
    for (uint32_t i = 0; i < 70; ++i) EXPECT_EQ(image[i], 0xc0000u + 4 * i);
    EXPECT_EQ(drv.bus_reads(), 70u);
    // A host model may say when the next transaction starts (the improved
    // board's sender, its data ready): later than the host overhead would.
    const sc_time later = dma.Now() + sc_time(5, sc_core::SC_US);
    dma.StartNextAt(later);
    drv.Write(0x0c, 0);
    EXPECT_EQ(seen.back().start, later);
    EXPECT_EQ(dma.Now(), later + write_bus);
    drv.Write(0x0c, 0);  // and then the host's own overhead again
    EXPECT_EQ(seen.back().start, later + write_bus + write_host);

    // The 1998 board: programmed I/O only, a block is single transfers.
    seen.clear();
    TlmDevice pio(host.socket, t, host.board, false);
    PciDriver drv2(pio);
    const sc_time t1 = pio.Now();
    drv2.WriteBlock(0x80000, words.data(), 5);
    ASSERT_EQ(seen.size(), 5u);
    for (uint32_t i = 0; i < 5; ++i) {
      EXPECT_EQ(seen[i].addr, 0x80000u + 4 * i);
      EXPECT_EQ(seen[i].words, std::vector<uint32_t>{1000 + i});
    }
    EXPECT_EQ(pio.Now(), t1 + 5 * (write_host + write_bus));
    // Voxels along a strided ray: the host's gather before each write.
    const sc_time gather(t.host.strided_voxel_s, SC_SEC);
    pio.set_voxel_host(gather);
    const uint16_t vox[] = {7, 0, 8, 0, 9};
    const sc_time t2 = pio.Now();
    drv2.WriteVoxels(vox, 3, 2);
    ASSERT_EQ(seen.size(), 8u);
    EXPECT_EQ(seen[7].words, std::vector<uint32_t>{9});
    EXPECT_EQ(seen[7].addr, regs::kVoxel);
    EXPECT_EQ(pio.Now(), t2 + 3 * (write_host + gather + write_bus));
    const sc_time t3 = pio.Now();
    EXPECT_EQ(drv2.Read(regs::kId), regs::kId);
    EXPECT_EQ(pio.Now(), t3 + read_host + read_bus);
    EXPECT_EQ(drv2.bus_writes(), 8u);
    EXPECT_EQ(drv2.bus_reads(), 1u);
    sc_core::sc_stop();
  };
  sc_core::sc_start();
  EXPECT_EQ(seen.size(), 9u) << "the host thread did not run to the end";
}

}  // namespace
}  // namespace vrc::host
