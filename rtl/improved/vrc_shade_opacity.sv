// SPDX-License-Identifier: MIT
// The shaded opacity of docs/DATAPATH.md ("The shaded sample"):
// a' = (a * Fg + h) >> 7, h = 64 when rounding to nearest. With Fg <= 128
// (the table clamps its entries) a' <= a, so a' fits the entry's byte.
module vrc_shade_opacity (
  input  logic [7:0] alpha_i,  // a, 0..128 from the table
  input  logic [7:0] fg_i,     // Fg, 0..128
  input  logic       round_i,  // 0: trunc, 1: nearest
  output logic [7:0] alpha_o   // a'
);
  logic [15:0] prod, sum;
  logic [7:0]  unused_bits;

  assign prod        = alpha_i * fg_i;
  assign sum         = prod + {9'b0, round_i, 6'b0};
  assign alpha_o     = sum[14:7];
  assign unused_bits = {sum[15], sum[6:0]};
endmodule : vrc_shade_opacity
