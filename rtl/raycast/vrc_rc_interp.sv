// SPDX-License-Identifier: MIT
// The trilinear interpolator (docs/DATAPATH.md "The trilinear value"): the
// eight corner voxels of an inside sample and its three 8-bit fractions in,
//
//   s = (sum over a, b, c of wx_a wy_b wz_c vol[x_a][y_b][z_c] + 2^23) >> 24,
//   wx_0 = 256 - fx, wx_1 = fx (and y, z alike),
//
// out, axis by axis with nothing rounded before the end: x (four lerps),
// then y (two), then z and the rounding, one register stage each. The
// partial sums are the contract's sum regrouped (exact integers), so the
// value is the contract's for every input.
//
// Signed = 0: voxels are unsigned VoxWidth-bit data (the sample value).
// Signed = 1: voxels are two's-complement (a gradient component), and >> is
// the arithmetic shift, a floor also of negative sums, as the contract's
// gradient at an angle asks.
//
// Corner (a, b, c) (a the x side: 0 for x0, 1 for x1) is voxel a + 2b + 4c
// of vox_i, at bits [(a + 2b + 4c) VoxWidth +: VoxWidth].
// Throughput one sample a clock; latency 3 clocks; valid/ready on both
// sides, the whole pipeline stalls while valid_o is held against !ready_i.
module vrc_rc_interp #(
  parameter int VoxWidth = 16,
  parameter int Signed   = 0,
  parameter int TagWidth = 1
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic                  valid_i,
  output logic                  ready_o,
  input  logic [8*VoxWidth-1:0] vox_i,
  input  logic [7:0]            fx_i,
  input  logic [7:0]            fy_i,
  input  logic [7:0]            fz_i,
  input  logic [TagWidth-1:0]   tag_i,
  output logic                  valid_o,
  input  logic                  ready_i,
  output logic [VoxWidth-1:0]   value_o,
  output logic [TagWidth-1:0]   tag_o
);
  // Internal width: signed, one bit more for unsigned data.
  localparam int SW = (Signed != 0) ? VoxWidth : VoxWidth + 1;

  logic en;
  assign en      = !valid_o || ready_i;
  assign ready_o = en;

  // The corners, SW bits two's complement (the lerps' ports are signed).
  logic [8*SW-1:0] corner;
  for (genvar k = 0; k < 8; k++) begin : g_corner
    if (Signed != 0) begin : g_s
      assign corner[k*SW +: SW] = vox_i[k*VoxWidth +: VoxWidth];
    end else begin : g_u
      assign corner[k*SW +: SW] = {1'b0, vox_i[k*VoxWidth +: VoxWidth]};
    end
  end

  // Stage 1: along x, rows (b, c) = k: corners 2k and 2k + 1.
  logic [4*(SW+8)-1:0] row_d, row_q;
  for (genvar k = 0; k < 4; k++) begin : g_x
    vrc_rc_lerp #(.InWidth(SW)) u_lerp (
      .a_i(corner[2*k*SW +: SW]), .b_i(corner[(2*k+1)*SW +: SW]), .f_i(fx_i),
      .y_o(row_d[k*(SW+8) +: SW+8]));
  end
  logic [7:0]          fy_q, fz1_q;
  logic [TagWidth-1:0] tag1_q;
  logic                valid1_q;

  // Stage 2: along y, planes c: rows 2c (b = 0) and 2c + 1 (b = 1).
  logic [2*(SW+16)-1:0] plane_d, plane_q;
  for (genvar c = 0; c < 2; c++) begin : g_y
    vrc_rc_lerp #(.InWidth(SW+8)) u_lerp (
      .a_i(row_q[2*c*(SW+8) +: SW+8]), .b_i(row_q[(2*c+1)*(SW+8) +: SW+8]), .f_i(fy_q),
      .y_o(plane_d[c*(SW+16) +: SW+16]));
  end
  logic [7:0]          fz2_q;
  logic [TagWidth-1:0] tag2_q;
  logic                valid2_q;

  // Stage 3: along z, then the rounding: (sum + 2^23) >>> 24.
  logic signed [SW+23:0] sum_d, rounded;
  vrc_rc_lerp #(.InWidth(SW+16)) u_lerp_z (
    .a_i(plane_q[0 +: SW+16]), .b_i(plane_q[SW+16 +: SW+16]), .f_i(fz2_q), .y_o(sum_d));
  assign rounded = (sum_d + (SW+24)'(1 << 23)) >>> 24;
  logic [SW-1:0]       value_q;
  logic [TagWidth-1:0] tag3_q;
  logic                valid3_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid1_q <= 1'b0;
      valid2_q <= 1'b0;
      valid3_q <= 1'b0;
    end else if (en) begin
      valid1_q <= valid_i;
      valid2_q <= valid1_q;
      valid3_q <= valid2_q;
    end
  end

  // The data registers need no reset: valid_q says when they hold a sample.
  always_ff @(posedge clk_i) begin
    if (en) begin
      row_q   <= row_d;
      fy_q    <= fy_i;
      fz1_q   <= fz_i;
      plane_q <= plane_d;
      fz2_q   <= fz1_q;
      value_q <= rounded[SW-1:0];
    end
  end
  // The tags move with the samples only: a bubble leaves a stage's tag as
  // it was (never read: valid_o qualifies tag_o). A wide tag (the sample
  // stage's: 24 gradients) then costs a Verilator model a copy a sample
  // rather than three a clock. (The arithmetic's registers load on every
  // enabled clock, so that the formal proof, tests/formal/, can make them
  // wires.)
  always_ff @(posedge clk_i) begin
    if (en && valid_i) tag1_q <= tag_i;
    if (en && valid1_q) tag2_q <= tag1_q;
    if (en && valid2_q) tag3_q <= tag2_q;
  end

  assign valid_o = valid3_q;
  assign tag_o   = tag3_q;
  assign value_o = value_q[VoxWidth-1:0];

  // The rounded value lies between the least and the greatest corner, so
  // its top 24 bits are its sign; unsigned data has a zero sign bit.
  logic [23:0] unused_rounded;
  assign unused_rounded = rounded[SW+23:SW];
  if (Signed == 0) begin : g_unused_sign
    logic unused_sign;
    assign unused_sign = value_q[SW-1];
  end
endmodule : vrc_rc_interp
