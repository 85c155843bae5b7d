// SPDX-License-Identifier: MIT
// The image's pixels in the ray generator's order (vrc_rc_raygen.sv, row by
// row or in strips of 2^StripLog2 columns), as SRAM pixel indices
// p = j W + i: the ray-casting core's pixel writer (vrc_rc_top.sv) writes
// its rays in the order they end, each at its own pixel's words
// 0x10000 + 2p and + 1. After start_i p_o is the first pixel's (0); each
// step_i moves it to the next pixel's. No multiplier: p moves by 1 along a
// row, to the row's start + W at a row's end, to the next strip's first
// column at a strip's end.
module vrc_rc_pixorder #(
  parameter bit Strips    = 1'b0,
  parameter int StripLog2 = 1,
  parameter int PXW       = 16
) (
  input  logic           clk_i,
  input  logic           rst_ni,
  input  logic [14:0]    width_i,
  input  logic [14:0]    height_i,
  input  logic           start_i,
  input  logic           step_i,
  output logic [PXW-1:0] p_o
);
  logic [14:0]    i_q, j_q, i0_q;
  logic [PXW-1:0] p_q, rowp_q;
  logic           row_end, last_j;
  assign row_end = i_q == width_i - 15'd1 || (Strips && &i_q[StripLog2-1:0]);
  assign last_j  = j_q == height_i - 15'd1;
  logic [14:0] next_i0;
  assign next_i0 = i0_q + (15'd1 << StripLog2);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      i_q <= '0;
      j_q <= '0;
      i0_q <= '0;
      p_q <= '0;
      rowp_q <= '0;
    end else if (start_i) begin
      i_q <= '0;
      j_q <= '0;
      i0_q <= '0;
      p_q <= '0;
      rowp_q <= '0;
    end else if (step_i) begin
      if (!row_end) begin
        i_q <= i_q + 15'd1;
        p_q <= p_q + 1'b1;
      end else if (!last_j) begin
        i_q <= i0_q;
        j_q <= j_q + 15'd1;
        rowp_q <= rowp_q + PXW'(width_i);
        p_q <= rowp_q + PXW'(width_i);
      end else begin
        // The next strip's top left (after the frame's last pixel: unused).
        i_q <= next_i0;
        j_q <= '0;
        i0_q <= next_i0;
        rowp_q <= PXW'(next_i0);
        p_q <= PXW'(next_i0);
      end
    end
  end
  assign p_o = p_q;
endmodule : vrc_rc_pixorder
