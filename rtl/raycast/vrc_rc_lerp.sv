// SPDX-License-Identifier: MIT
// One axis of the trilinear value (docs/DATAPATH.md "The trilinear value"):
// (256 - f) a + f b, exactly, as 256 a + f (b - a), one multiplier of the
// 8-bit fraction by a difference instead of two. Combinational; signed
// operands (an unsigned voxel enters with a zero sign bit). The result lies
// between 256 min(a, b) and 256 max(a, b), so InWidth + 8 bits hold it.
module vrc_rc_lerp #(
  parameter int InWidth = 17
) (
  input  logic signed [InWidth-1:0] a_i,
  input  logic signed [InWidth-1:0] b_i,
  input  logic        [7:0]         f_i,
  output logic signed [InWidth+7:0] y_o
);
  localparam int ProdWidth = InWidth + 10;

  logic signed [InWidth:0]     diff;
  logic signed [8:0]           f9;
  logic signed [ProdWidth-1:0] a_ext, prod, sum;

  assign diff  = b_i - a_i;
  assign f9    = $signed({1'b0, f_i});
  assign a_ext = ProdWidth'(a_i);
  assign prod  = diff * f9;
  assign sum   = (a_ext <<< 8) + prod;
  assign y_o   = sum[InWidth+7:0];

  logic [1:0] unused_sum;
  assign unused_sum = sum[ProdWidth-1:InWidth+8];
endmodule : vrc_rc_lerp
