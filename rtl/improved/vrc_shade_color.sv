// SPDX-License-Identifier: MIT
// One shaded colour channel of docs/DATAPATH.md ("The shaded sample"):
// X' = min((X * Fd + 255 * Fs + h) >> 7, 255), h = 64 when rounding to
// nearest; 255 * Fs is (Fs << 8) - Fs, as the contract's datapath has it.
module vrc_shade_color (
  input  logic [7:0] color_i,  // X, 0..255 from the table
  input  logic [7:0] fd_i,     // Fd, 128 = 1.0
  input  logic [7:0] fs_i,     // Fs, 128 = 1.0
  input  logic       round_i,  // 0: trunc, 1: nearest
  output logic [7:0] color_o   // X'
);
  logic [16:0] diffuse, specular, sum;
  logic [6:0]  unused_low;

  assign diffuse  = {1'b0, 16'(color_i * fd_i)};
  assign specular = {1'b0, fs_i, 8'b0} - {9'b0, fs_i};
  assign sum      = diffuse + specular + {10'b0, round_i, 6'b0};
  assign color_o  = (sum[16:15] != 2'b00) ? 8'hff : sum[14:7];
  assign unused_low = sum[6:0];
endmodule : vrc_shade_color
