// SPDX-License-Identifier: MIT
// The ray-casting core's shading stage (docs/DATAPATH.md "The shaded
// sample"), the improved core's blocks reused: the entry (a, R, G, B) of the
// sample's value with the reflectance entry (Fd, Fs) of its direction index
// and the gradient-opacity entry Fg of its magnitude index,
//
//   a' = (a Fg + h) >> 7 (vrc_shade_opacity)
//   X' = min((X Fd + 255 Fs + h) >> 7, 255) (vrc_shade_color)
//
// The gradient-opacity table is the improved core's vrc_imp_gtable (256
// bytes on chip, written while no frame runs, a write above 128 stored as
// 128), read one clock before the entry is shaded. Without refl_i's map
// (refl_en_i low) Fd = 128, Fs = 0; without the table (gop_en_i low)
// Fg = 128: the identity, so an unshaded entry passes bit for bit.
module vrc_rc_shade (
  input  logic        clk_i,
  input  logic        refl_en_i,
  input  logic        gop_en_i,
  input  logic        round_i,
  // The gradient-opacity table: the host's writes, the sample's read.
  input  logic        fg_we_i,
  input  logic [7:0]  fg_waddr_i,
  input  logic [7:0]  fg_wdata_i,
  input  logic        fg_re_i,
  input  logic [7:0]  fg_raddr_i,   // the magnitude index, a clock before entry_i
  input  logic [31:0] entry_i,      // {a, R, G, B}
  input  logic [15:0] refl_i,       // Fd << 8 | Fs
  output logic [31:0] entry_o
);
  logic [7:0]  fg_q, fg, fd, fs;
  logic [31:0] shaded;

  vrc_imp_gtable u_gtable (
    .clk_i, .we_i(fg_we_i), .waddr_i(fg_waddr_i), .wdata_i(fg_wdata_i), .re_i(fg_re_i),
    .raddr_i(fg_raddr_i), .rdata_o(fg_q));

  assign fg = gop_en_i ? fg_q : 8'd128;
  assign fd = refl_en_i ? refl_i[15:8] : 8'd128;
  assign fs = refl_en_i ? refl_i[7:0] : 8'd0;

  vrc_shade_opacity u_alpha (
    .alpha_i(entry_i[31:24]), .fg_i(fg), .round_i, .alpha_o(shaded[31:24]));
  for (genvar c = 0; c < 3; c++) begin : g_color
    vrc_shade_color u_color (
      .color_i(entry_i[8*c +: 8]), .fd_i(fd), .fs_i(fs), .round_i,
      .color_o(shaded[8*c +: 8]));
  end
  assign entry_o = shaded;
endmodule : vrc_rc_shade
