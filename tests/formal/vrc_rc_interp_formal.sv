// SPDX-License-Identifier: MIT
// The ray-casting core's trilinear interpolator (rtl/raycast/vrc_rc_interp.sv,
// vrc_rc_lerp.sv) against the contract's trilinear value (docs/DATAPATH.md
// "The trilinear value"), proved by scripts/formal.sh (group RCINTERP) in
// four parts (docs/RAYCAST.md "How it is proved"; R4 at the end of this file):
//
//   R1  vrc_rc_interp_formal: the interpolator's composition. Every input
//       free, ready_i high, and the pipeline's flip-flops made wires (Yosys
//       maps each to a buffer, scripts/formal.sh), so the function proved is
//       the one from the corners and weights to value_o, each register's
//       input taken as its output: which corner and which weight reach which
//       lerp (fy_q is fy_i, fz2_q is fz_i), the widths, the rounding. Not
//       proved here: the latency and the stalls (the 3-clock alignment of
//       each weight with its stage), which the simulation tests check.
//       The reference is the contract's sum regrouped
//       axis by axis, written here, each axis sum a vrc_rc_lerp (R3 and R2
//       prove what a lerp computes), then + 2^23 and >>> 24 in a width that
//       cannot wrap, then the low VoxWidth bits. It proves the corner order,
//       which weight goes to which axis, the stage widths, the rounding.
//   R3  vrc_rc_lerp_formal: one lerp against (256 - f) a + f b, exactly (no
//       wrap), for one weight F with a and b free (one proof a weight).
//   R2  (SMT-LIB written by scripts/formal.sh, z3) the algebra: 256 a +
//       f (b - a) = (256 - f) a + f b, the nested sum equals the contract's
//       eight products, and each lerp's value fits its InWidth + 8 bits.
//
// VRC_RC_WRONG_ROUND drops the reference's rounding bit (2^23): R1 must then
// be refuted (formal.sh --wrong-ref).
// The configuration comes as defines (Yosys 0.23 fails an internal assertion
// on hierarchy -chparam here): VRC_RC_VOX, VRC_RC_SIGNED.
`ifndef VRC_RC_VOX
`define VRC_RC_VOX 16
`endif
`ifndef VRC_RC_SIGNED
`define VRC_RC_SIGNED 0
`endif
module vrc_rc_interp_formal #(
  parameter int VoxWidth = `VRC_RC_VOX,
  parameter int Signed   = `VRC_RC_SIGNED
) (
  input logic                  clk_i,
  input logic [8*VoxWidth-1:0] vox_i,
  input logic [7:0]            fx_i,
  input logic [7:0]            fy_i,
  input logic [7:0]            fz_i
);
  localparam int SW = (Signed != 0) ? VoxWidth : VoxWidth + 1;

  logic                valid_o, ready_o;
  logic [VoxWidth-1:0] value_o;
  logic [0:0]          tag_o;
  vrc_rc_interp #(.VoxWidth(VoxWidth), .Signed(Signed), .TagWidth(1)) u_dut (
    .clk_i(clk_i), .rst_ni(1'b1), .valid_i(1'b1), .ready_o(ready_o), .vox_i(vox_i),
    .fx_i(fx_i), .fy_i(fy_i), .fz_i(fz_i), .tag_i(1'b0), .valid_o(valid_o), .ready_i(1'b1),
    .value_o(value_o), .tag_o(tag_o));

  logic [8*VoxWidth-1:0] vox;
  logic [7:0]            fx, fy, fz;
  assign vox = vox_i;
  assign fx  = fx_i;
  assign fy  = fy_i;
  assign fz  = fz_i;

  // The corners as signed SW-bit integers; corner (a, b, c) is a + 2b + 4c.
  logic signed [SW-1:0] v [8];
  for (genvar k = 0; k < 8; k++) begin : g_v
    if (Signed != 0) begin : g_s
      assign v[k] = vox[k*VoxWidth +: VoxWidth];
    end else begin : g_u
      assign v[k] = {1'b0, vox[k*VoxWidth +: VoxWidth]};
    end
  end
  // sum over a of wx_a v[a, b, c], then over b with wy, then over c with wz.
  logic signed [SW+7:0]  sx [4];
  logic signed [SW+15:0] sy [2];
  logic signed [SW+23:0] sz;
  for (genvar bc = 0; bc < 4; bc++) begin : g_sx
    vrc_rc_lerp #(.InWidth(SW)) u_x (.a_i(v[2*bc]), .b_i(v[2*bc+1]), .f_i(fx), .y_o(sx[bc]));
  end
  for (genvar c = 0; c < 2; c++) begin : g_sy
    vrc_rc_lerp #(.InWidth(SW+8)) u_y (.a_i(sx[2*c]), .b_i(sx[2*c+1]), .f_i(fy), .y_o(sy[c]));
  end
  vrc_rc_lerp #(.InWidth(SW+16)) u_z (.a_i(sy[0]), .b_i(sy[1]), .f_i(fz), .y_o(sz));
  // (sum + 2^23) >> 24, a floor, two bits wider than the sum.
  logic signed [SW+25:0] wide, rounded;
`ifdef VRC_RC_WRONG_ROUND
  assign wide = (SW+26)'(sz);
`else
  assign wide = (SW+26)'(sz) + (SW+26)'(1 << 23);
`endif
  assign rounded = wide >>> 24;

`ifdef FORMAL
  always_comb begin
    assert (value_o == rounded[VoxWidth-1:0]);
    assert (valid_o);
  end
`endif
  logic unused;
  assign unused = ^{ready_o, tag_o, rounded[SW+25:VoxWidth]};
endmodule : vrc_rc_interp_formal

// R3: one lerp at weight F, a and b free, against (256 - F) a + F b computed
// two bits wider than the lerp's result, so a wrap would show.
`ifndef VRC_RC_LERP_W
`define VRC_RC_LERP_W 9
`endif
`ifndef VRC_RC_LERP_F
`define VRC_RC_LERP_F 0
`endif
module vrc_rc_lerp_formal #(
  parameter int InWidth = `VRC_RC_LERP_W,
  parameter int F       = `VRC_RC_LERP_F
) (
  // a and b interleaved bit by bit (a[i] at 2i, b[i] at 2i + 1): the order
  // ABC's BDDs see them in, which keeps the adders' BDDs small.
  input logic [2*InWidth-1:0] ab_i
);
  logic signed [InWidth-1:0] a, b;
  for (genvar i = 0; i < InWidth; i++) begin : g_ab
    assign a[i] = ab_i[2*i];
    assign b[i] = ab_i[2*i+1];
  end
  logic signed [InWidth+7:0] y;
  vrc_rc_lerp #(.InWidth(InWidth)) u_dut (.a_i(a), .b_i(b), .f_i(8'(F)), .y_o(y));
  logic signed [InWidth+9:0] want, got;
  assign want = (InWidth+10)'(256 - F) * (InWidth+10)'(a) + (InWidth+10)'(F) * (InWidth+10)'(b);
  assign got  = (InWidth+10)'(y);
`ifdef FORMAL
  always_comb assert (got == want);
`endif
endmodule : vrc_rc_lerp_formal

// R4: one lerp with a, b and the weight f all free, against 256 a + f (b - a)
// computed in InWidth + 12 bits (nothing wraps there: |b - a| < 2^InWidth,
// f < 2^8) and compared modulo 2^(InWidth + 8), the lerp's output width. It
// proves every width, sign and zero extension, the shift and the truncation
// of vrc_rc_lerp for every weight at once; the algebra that remains is R2's
// in integers: 256 a + f (b - a) = (256 - f) a + f b (A1), and that value
// lies in 256 lo .. 256 hi (A3), inside InWidth + 8 signed bits, where
// equality modulo 2^(InWidth + 8) is equality. So R4 + R2 is the contract's
// (256 - f) a + f b exactly, at every InWidth R4 runs.
`ifndef VRC_RC_LERP_MOD_W
`define VRC_RC_LERP_MOD_W 17
`endif
module vrc_rc_lerp_mod_formal #(
  parameter int InWidth = `VRC_RC_LERP_MOD_W
) (
  input logic signed [InWidth-1:0] a_i,
  input logic signed [InWidth-1:0] b_i,
  input logic        [7:0]         f_i
);
  logic signed [InWidth+7:0] y;
  vrc_rc_lerp #(.InWidth(InWidth)) u_dut (.a_i(a_i), .b_i(b_i), .f_i(f_i), .y_o(y));
  logic signed [InWidth+11:0] a_w, b_w, f_w, want;
  assign a_w  = (InWidth+12)'(a_i);            // sign-extended (a_i is signed)
  assign b_w  = (InWidth+12)'(b_i);
  assign f_w  = (InWidth+12)'({4'b0, f_i});    // zero-extended: 0 .. 255
  assign want = a_w * (InWidth+12)'(256) + f_w * (b_w - a_w);
`ifdef FORMAL
  always_comb assert (y == want[InWidth+7:0]);
`endif
  logic unused;
  assign unused = ^want[InWidth+11:InWidth+8];
endmodule : vrc_rc_lerp_mod_formal
