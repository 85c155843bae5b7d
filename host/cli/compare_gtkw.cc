// SPDX-License-Identifier: MIT
#include "host/cli/compare_gtkw.h"

#include <algorithm>
#include <string>

#include "host/core/strings.h"

namespace vrc::cli {

namespace {

using host::Printf;

// The waveform's window (DatapathGtkw): GTKWave shows 2^-zoom ns in 200
// pixels (its zoom base is 2), so at zoom -4.5 a wave area of about 1100
// of the window's 1400 pixels spans some 124 ns (62 clocks), and anything
// wider than 500 pixels (56 ns) still shows the marker kGtkwLeadNs in.
constexpr int kGtkwWidth = 1400, kGtkwHeight = 900, kGtkwSignalsWidth = 250;
constexpr double kGtkwZoom = -4.5;
constexpr long long kGtkwLeadNs = 48;
// The window's span at that zoom as GTKWave reckons it (1100 pixels, 124 ns;
// some 117 show in a 1400-pixel window under Xvfb), with a margin: GTKWave
// ignores a [timestart] whose window would run past the dump's end and
// opens at the dump's start instead (seen: 116 ns before the end was
// ignored, 124 taken), so the start is held that far before the end.
constexpr long long kGtkwSpanNs = 128;

// A save file being written: its header (title, dump file, window,
// markers), then groups of traces.
class Gtkw {
 public:
  // The display flags of a trace: hex, decimal, one bit.
  static constexpr int kHex = 22, kDec = 24, kBit = 28;

  Gtkw(const std::string& dumpfile, long long marker_ns, const std::string& title,
       long long end_ns) {
    g_ = "[*] " + title + "\n";
    g_ += "[*] Time in ns, one clock 2 ns (board cycle n's rising edge at 2n ns).\n";
    if (!dumpfile.empty()) g_ += "[dumpfile] \"" + dumpfile + "\"\n";
    long long start = marker_ns < 0 ? 0 : marker_ns - kGtkwLeadNs;
    if (marker_ns >= 0 && end_ns >= 0) start = std::min(start, end_ns - kGtkwSpanNs);
    start = std::max(0LL, start);
    g_ += "[timestart] " + std::to_string(start) + "\n";
    g_ += Printf("[size] %d %d\n[pos] -1 -1\n", kGtkwWidth, kGtkwHeight);
    g_ += Printf("*%.6f %lld", kGtkwZoom, marker_ns);
    for (int i = 0; i < 26; ++i) g_ += i == 0 ? " " + std::to_string(marker_ns) : " -1";
    g_ += "\n";
    if (marker_ns >= 0) g_ += "[markername] Afirst difference\n";
    g_ += Printf("[signals_width] %d\n[sst_expanded] 0\n", kGtkwSignalsWidth);
  }
  // One trace: its display flags (@22 hex, @24 decimal, @28 a bit), colour
  // (GTKWave's rainbow: 1 red, 3 yellow; 0 the default) and alias (no
  // braces in it: GTKWave 3.3 then drops the trace).
  void Trace(int f, const std::string& sig, const std::string& label = "", int color = 0) {
    if (f != flags_) g_ += Printf("@%d\n", flags_ = f);
    if (color != 0) g_ += Printf("[color] %d\n", color);
    g_ += (label.empty() ? "" : "+{" + label + "} ") + sig + "\n";
  }
  template <typename Body>
  void Group(const std::string& name, const Body& body) {
    g_ += "@800200\n-" + name + "\n";
    flags_ = 800200;
    body();
    g_ += "@1000200\n-" + name + "\n";
    flags_ = 1000200;
  }
  // The bus pins, the same on every core.
  void Bus() {
    Group("bus", [&] {
      Trace(kBit, "vrc.clk_i");
      Trace(kBit, "vrc.rst_ni");
      Trace(kHex, "vrc.bus_addr_i[19:0]");
      Trace(kHex, "vrc.bus_wdata_i[31:0]");
      Trace(kBit, "vrc.bus_we_i");
      Trace(kBit, "vrc.bus_re_i");
      Trace(kBit, "vrc.bus_ready_o");
      Trace(kHex, "vrc.bus_rdata_o[31:0]");
    });
  }
  const std::string& text() const { return g_; }

 private:
  std::string g_;
  int flags_ = -1;
};

std::string Range(int bits) { return "[" + std::to_string(bits - 1) + ":0]"; }

}  // namespace

std::string DatapathGtkw(const std::string& dumpfile, int bits, long long marker_ns,
                         const std::string& title, long long end_ns) {
  const std::string r = Range(bits), r4 = Range(4 * bits);
  const std::string top = "vrc.vrc_top.", dp = top + "u_datapath.";
  Gtkw g(dumpfile, marker_ns, title, end_ns);
  constexpr int kHex = Gtkw::kHex, kDec = Gtkw::kDec, kBit = Gtkw::kBit;
  g.Bus();
  g.Group("voxel and its map entry", [&] {
    g.Trace(kDec, top + "u_voxel_reg.voxel_q[15:0]", "voxel");
    g.Trace(kBit, top + "entry_valid", "entry valid");
    g.Trace(kHex, dp + "entry_i[31:0]", "entry");
    g.Trace(kHex, dp + "u_opacity.alpha_i[7:0]", "entry a");
    g.Trace(kHex, dp + "u_red.color_i[7:0]", "entry r");
    g.Trace(kHex, dp + "u_green.color_i[7:0]", "entry g");
    g.Trace(kHex, dp + "u_blue.color_i[7:0]", "entry b");
  });
  g.Group("datapath: rtl beside software", [&] {
    g.Trace(kBit, dp + "clear_i", "clear");
    g.Trace(kBit, dp + "en_i", "enable");
    g.Trace(kBit, dp + "round_i", "round");
    g.Trace(kDec, dp + "u_opacity.t" + r, "t = ONE - A");
    g.Trace(kDec, dp + "weight" + r, "w");
    g.Trace(kBit, "vrc.expect_miss_o", "rtl != software", 1);
    g.Trace(kDec, dp + "u_opacity.acc_q" + r, "A");
    g.Trace(kDec, "vrc.expect_a_i" + r, "A software", 3);
    g.Trace(kDec, dp + "u_red.acc_q" + r, "R");
    g.Trace(kDec, "vrc.expect_r_i" + r, "R software", 3);
    g.Trace(kDec, dp + "u_green.acc_q" + r, "G");
    g.Trace(kDec, "vrc.expect_g_i" + r, "G software", 3);
    g.Trace(kDec, dp + "u_blue.acc_q" + r, "B");
    g.Trace(kDec, "vrc.expect_b_i" + r, "B software", 3);
    g.Trace(kBit, "vrc.expect_valid_i", "software valid");
  });
  g.Group("fault port {A, R, G, B}", [&] {
    g.Trace(kHex, "vrc.fault_xor_i" + r4, "fault xor");
    g.Trace(kHex, "vrc.fault_set_i" + r4, "fault set");
    g.Trace(kHex, "vrc.fault_clr_i" + r4, "fault clr");
  });
  return g.text();
}

std::string ImprovedGtkw(const std::string& dumpfile, int bits, long long marker_ns,
                         const std::string& title, long long end_ns) {
  const std::string r = Range(bits), r4 = Range(4 * bits);
  const std::string top = "vrc.vrc_imp_top.", st = top + "u_stream.", dp = top + "u_datapath.";
  Gtkw g(dumpfile, marker_ns, title, end_ns);
  constexpr int kHex = Gtkw::kHex, kDec = Gtkw::kDec, kBit = Gtkw::kBit;
  g.Bus();
  g.Group("voxel FIFO (two voxels a word, or one shaded sample)", [&] {
    g.Trace(kBit, top + "fifo_push", "push");
    g.Trace(kHex, top + "fifo_wdata[39:0]", "in");
    g.Trace(kBit, top + "fifo_pop", "pop");
    g.Trace(kHex, top + "fifo_rdata[39:0]", "out");
    g.Trace(kBit, top + "fifo_empty", "empty");
  });
  g.Group("sample and its map entry (bank A)", [&] {
    g.Trace(kDec, st + "phase_q[2:0]", "phase (1 HI, 2 LO, 3 MHI, 4 MLO)");
    g.Trace(kDec, st + "voxel_q[15:0]", "voxel");
    g.Trace(kBit, st + "shaded_q", "shaded sample");
    g.Trace(kHex, st + "lut_dq_i[15:0]", "entry word (HI: a r, LO: g b)");
  });
  g.Group("shading stage", [&] {
    g.Trace(kDec, st + "dir_q[14:0]", "direction index");
    g.Trace(kHex, st + "refl_cur[15:0]", "reflectance Fd:Fs read");
    g.Trace(kHex, st + "refl_q[15:0]", "Fd:Fs kept for LO");
    g.Trace(kDec, st + "fg_eff[7:0]", "Fg");
    g.Trace(kHex, st + "hi_q[15:0]", "a':R'");
    g.Trace(kHex, st + "green_s[7:0]", "G'");
    g.Trace(kHex, st + "blue_s[7:0]", "B'");
  });
  g.Group("datapath (the software's values: compare's report)", [&] {
    g.Trace(kBit, dp + "clear_i", "clear");
    g.Trace(kBit, dp + "en_i", "enable");
    g.Trace(kBit, dp + "round_i", "round");
    g.Trace(kHex, dp + "entry_i[31:0]", "shaded entry");
    g.Trace(kDec, dp + "u_opacity.t" + r, "t = ONE - A");
    g.Trace(kDec, dp + "weight" + r, "w");
    g.Trace(kDec, dp + "u_opacity.acc_q" + r, "A");
    g.Trace(kDec, dp + "u_red.acc_q" + r, "R");
    g.Trace(kDec, dp + "u_green.acc_q" + r, "G");
    g.Trace(kDec, dp + "u_blue.acc_q" + r, "B");
  });
  g.Group("MIP / MinIP", [&] {
    g.Trace(kDec, top + "mode[1:0]", "mode (0 composite, 1 mip, 2 minip)");
    g.Trace(kDec, st + "m_q[15:0]", "m");
  });
  g.Group("fault ports", [&] {
    g.Trace(kHex, "vrc.fault_xor_i" + r4, "fault xor A:R:G:B");
    g.Trace(kHex, "vrc.fault_set_i" + r4, "fault set");
    g.Trace(kHex, "vrc.fault_clr_i" + r4, "fault clr");
    g.Trace(kHex, "vrc.fault_shade_xor_i[31:0]", "fault xor a':R':Fd:Fs");
    g.Trace(kHex, "vrc.fault_m_xor_i[15:0]", "fault xor m");
    g.Trace(kBit, "vrc.fault_hi_o", "HI");
    g.Trace(kBit, "vrc.fault_take_o", "sample taken");
  });
  return g.text();
}

std::string RaycastGtkw(const std::string& dumpfile, int bits, long long marker_ns,
                        const std::string& title, long long end_ns) {
  const std::string r = Range(bits), r4 = Range(4 * bits);
  const std::string top = "vrc.vrc_rc_top.", rg = top + "u_raygen.", ca = top + "u_cache.",
                    ip = top + "u_sample.u_interp.", dp = top + "u_datapath.";
  Gtkw g(dumpfile, marker_ns, title, end_ns);
  constexpr int kHex = Gtkw::kHex, kDec = Gtkw::kDec, kBit = Gtkw::kBit;
  g.Bus();
  g.Group("ray generator", [&] {
    g.Trace(kBit, rg + "valid_o", "beat");
    g.Trace(kBit, rg + "ready_i", "taken");
    g.Trace(kDec, rg + "pix_i_o[14:0]", "pixel i");
    g.Trace(kDec, rg + "pix_j_o[14:0]", "pixel j");
    g.Trace(kDec, rg + "k_o[19:0]", "step k");
    g.Trace(kHex, rg + "pos_o[119:0]", "P z:y:x Q16, 40 bits each");
    g.Trace(kHex, rg + "cell_o[47:0]", "cell z:y:x");
    g.Trace(kBit, rg + "inside_o", "inside");
    g.Trace(kBit, rg + "ray_end_o", "ray end");
    g.Trace(kBit, rg + "skip_i", "leap");
  });
  g.Group("occupancy map", [&] {
    g.Trace(kBit, top + "occ_skip", "block skipped");
    g.Trace(kBit, top + "f_sample", "sample kept");
  });
  g.Group("voxel cache", [&] {
    g.Trace(kBit, ca + "in_valid_i", "cell in");
    g.Trace(kBit, ca + "in_ready_o", "cell taken");
    g.Trace(kBit, ca + "out_valid_o", "corners out");
    g.Trace(kHex, ca + "out_vox_o[127:0]", "corners, corner 0 low");
    g.Trace(kDec, ca + "cnt_hits_o[31:0]", "hits");
    g.Trace(kDec, ca + "cnt_misses_o[31:0]", "misses", 1);
    g.Trace(kBit, ca + "req_valid_o", "burst asked");
    g.Trace(kHex, ca + "req_addr_o[23:0]", "burst word");
    g.Trace(kBit, ca + "rd_valid_i", "burst back");
  });
  g.Group("SDRAM pins (command: CS RAS CAS WE, low active)", [&] {
    g.Trace(kBit, "vrc.sdram_cs_no", "CS#");
    g.Trace(kBit, "vrc.sdram_ras_no", "RAS#");
    g.Trace(kBit, "vrc.sdram_cas_no", "CAS#");
    g.Trace(kBit, "vrc.sdram_we_no", "WE#");
    g.Trace(kDec, "vrc.sdram_ba_o[1:0]", "bank");
    g.Trace(kHex, "vrc.sdram_a_o[12:0]", "address");
    g.Trace(kHex, "vrc.sdram_dq_i[15:0]", "data in");
  });
  g.Group("interpolator", [&] {
    g.Trace(kBit, ip + "valid_o", "value valid");
    g.Trace(kDec, ip + "value_o[15:0]", "trilinear value");
  });
  g.Group("datapath (the software's values: compare's report)", [&] {
    g.Trace(kBit, "vrc.probe_take_o", "sample taken");
    g.Trace(kDec, "vrc.probe_pix_o[15:0]", "its pixel");
    g.Trace(kHex, "vrc.probe_entry_o[31:0]", "its entry");
    g.Trace(kBit, dp + "clear_i", "clear");
    g.Trace(kBit, dp + "round_i", "round");
    g.Trace(kDec, dp + "u_opacity.acc_q" + r, "A", 3);
    g.Trace(kDec, dp + "u_red.acc_q" + r, "R");
    g.Trace(kDec, dp + "u_green.acc_q" + r, "G");
    g.Trace(kDec, dp + "u_blue.acc_q" + r, "B");
  });
  g.Group("fault ports", [&] {
    g.Trace(kDec, "vrc.fault_reg_i[3:0]", "register (0 none)");
    g.Trace(kDec, "vrc.fault_kind_i[1:0]", "kind (0 flip, 1 stuck0, 2 stuck1)");
    g.Trace(kDec, "vrc.fault_bit_i[7:0]", "bit");
  });
  return g.text();
}

}  // namespace vrc::cli
