// SPDX-License-Identifier: MIT
// The contract's shading anchors (docs/DATAPATH.md "The shaded sample",
// literal numbers in tests/contract_anchors.h) on the SystemC improved
// boards of every width the anchors need: the improved board's driver
// (host/driver/imp_driver.h) over the systemc engine's TLM device, with
// tables of its own, so that each anchor sample meets exactly its (Fd, Fs,
// Fg): entries of the reflectance map at both halves of a window word and
// the zero gradient's REFL_ZERO, gradient-opacity entries around filler
// that would show. One SystemC hierarchy, run once.
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "host/driver/bus_timing.h"
#include "host/driver/imp_driver.h"
#include "host/engines/systemc/tlm_device.h"
#include "sim/systemc/sc_board.h"
#include "tests/contract_anchors.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

class Tester : public sc_core::sc_module {
 public:
  struct Board {
    int bits;
    std::unique_ptr<sim::ScBoard> board;
    std::unique_ptr<tlm_utils::simple_initiator_socket<Tester>> socket;
  };
  std::vector<Board> boards;
  std::function<void(Tester&)> body;

  SC_HAS_PROCESS(Tester);
  explicit Tester(const sc_core::sc_module_name& n) : sc_module(n) {
    for (int w : sim::ScBuiltWidths()) {
      Board b;
      b.bits = w;
      b.board = sim::MakeScBoard(sim::BoardOrg::kImproved, w, "improved_b" + std::to_string(w),
                                 100e6 / 3);
      b.socket = std::make_unique<tlm_utils::simple_initiator_socket<Tester>>(
          ("socket_b" + std::to_string(w)).c_str());
      b.socket->bind(b.board->pci);
      boards.push_back(std::move(b));
    }
    SC_THREAD(Run);
  }
  Board* Find(int bits) {
    for (Board& b : boards) {
      if (b.bits == bits) return &b;
    }
    return nullptr;
  }

 private:
  void Run() {
    body(*this);
    sc_core::sc_stop();
  }
};

void RunTester(std::function<void(Tester&)> body) {
  setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", 1);
  static Tester* tester = new Tester("tester");
  tester->body = std::move(body);
  sc_core::sc_start();
}

TEST(SystemcShadeAnchors, ShadedSampleAnchorsOnEveryWidth) {
  const unsigned seed = test::Seed();
  RunTester([seed](Tester& t) {
    std::mt19937 rng(seed);
    // Sample i: value 10 (i + 1), its entry; direction and magnitude
    // indices chosen for (Fd, Fs) and Fg.
    const uint32_t dirs[4] = {100, 16383, 1, kDirZero};
    const uint32_t mags[4] = {0, 255, 7, 9};
    MapTable map(8);
    for (uint32_t e = 0; e < map.size(); ++e) map.set_entry(e, test::RandomMap(rng, 8).entry(e));
    ShadeTables tables;
    tables.shade = tables.gradient_opacity = true;
    tables.reflect.resize(kDirEntries);
    // Filler never 128 << 8 (the identity): a wrong entry read shows.
    for (uint16_t& w : tables.reflect) w = static_cast<uint16_t>((rng() % 100) << 8 | rng() % 256);
    for (uint8_t& f : tables.fg) f = static_cast<uint8_t>(rng() % 100);
    std::vector<ShadedSample> samples;
    for (int i = 0; i < 4; ++i) {
      const test::ShadeAnchorSample& s = test::kShadeSamples[i];
      map.set_entry(10 * (i + 1), test::AnchorWord(s.entry));
      tables.reflect[dirs[i]] = static_cast<uint16_t>(s.fd << 8 | s.fs);
      tables.fg[mags[i]] = static_cast<uint8_t>(s.fg);
      samples.push_back(ShadedSample{static_cast<uint16_t>(10 * (i + 1)),
                                     static_cast<uint16_t>(dirs[i]),
                                     static_cast<uint8_t>(mags[i])});
    }
    for (const test::AnchorRow& row : test::kShadeRows) {
      Tester::Board* b = t.Find(row.bits);
      ASSERT_NE(b, nullptr) << "no SystemC board of B = " << row.bits << " built (VRC_SC_WIDTHS)";
      TlmDevice dev(*b->socket, BusTiming::Paper1998(), *b->board, true);
      ImpDriver d(dev);
      d.UploadTable(map);
      d.UploadShading(tables);
      d.SetMode(RenderMode::kComposite);
      d.SetRounding(row.nearest ? Rounding::kNearest : Rounding::kTrunc);
      for (uint32_t k = 1; k <= 4; ++k) {
        d.StartPass(k, 0);
        d.SendShaded(samples.data(), k);
        const ImpPixel p = d.ReadImage(1, RenderMode::kComposite)[0];
        const test::AnchorState& w = row.after[k - 1];
        EXPECT_EQ(p.acc, (Accum{w.r, w.g, w.b, w.a}))
            << "shading " << test::AnchorName(row, static_cast<int>(k) - 1) << ": got A "
            << p.acc.a << " Cr " << p.acc.r << " Cg " << p.acc.g << " Cb " << p.acc.b;
      }
      // The same samples as plain voxels: the stage is off for them (Fd =
      // 128, Fs = 0, Fg = 128), so one sample's A is its entry's a, scaled.
      d.StartPass(1, 0);
      const uint16_t v = samples[1].value;
      d.SendVoxels(&v, 1);
      const ImpPixel q = d.ReadImage(1, RenderMode::kComposite)[0];
      EXPECT_EQ(q.acc.a, test::kShadeSamples[1].entry.a << (row.bits - 8)) << row.bits;
    }
  });
}

}  // namespace
}  // namespace vrc::host
