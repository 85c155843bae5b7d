// SPDX-License-Identifier: MIT
// One axis of the ray-casting core's interpolator (rtl/raycast/vrc_rc_lerp.sv,
// 256 a + f (b - a)) against the contract's two weights of that axis,
// (256 - f) a + f b (docs/DATAPATH.md "The trilinear value"), for every a,
// b and f, computed 16 bits wider so that nothing wraps. Combinational.
// -DVRC_REF_WRONG makes the reference's weight 255 - f (must fail).
module vrc_rc_lerp_formal #(
  parameter int unsigned InWidth = 17,
  parameter int unsigned F       = 0
) (
  input logic signed [InWidth-1:0] a_i,
  input logic signed [InWidth-1:0] b_i
);
  localparam int unsigned RW = InWidth + 24;
  logic signed [InWidth+7:0] y;
  vrc_rc_lerp #(.InWidth(InWidth)) u_dut (.a_i(a_i), .b_i(b_i), .f_i(8'(F)), .y_o(y));

  logic signed [RW-1:0] a, b, f, w0, expect_y;
  assign a = RW'(a_i);
  assign b = RW'(b_i);
  assign f = RW'(F);
`ifdef VRC_REF_WRONG
  assign w0 = RW'(255) - f;
`else
  assign w0 = RW'(256) - f;
`endif
  assign expect_y = w0 * a + f * b;

`ifdef FORMAL
  always_comb begin
    assert (RW'(y) == expect_y);
  end
`endif
endmodule : vrc_rc_lerp_formal
