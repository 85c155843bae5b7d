// SPDX-License-Identifier: MIT
// A sample's gradient at an angle and its two shading addresses
// (docs/DATAPATH.md "Shading"): the eight corner voxels' gradients
// (vrc_rc_cdiff, or a gradient volume) trilinear with the value's own 8-bit
// weights, (sum + 2^23) >> 24 a floor, one vrc_rc_interp (signed) a
// component; then vrc_rc_gidx: the octahedral direction index (0 .. 16384)
// and the magnitude index (0 .. 255).
//
// grad_i: corner k (a + 2b + 4c, as vrc_rc_interp's voxels) component c
// (x, y, z) at [(3k + c) GW +: GW], GW = VoxWidth + 1 bits signed.
// Latency 3 + 20 = 23 clocks at VoxWidth = 16 (3 + VoxWidth + 4 in
// general); one sample a clock; valid/ready, stalling as a whole.
module vrc_rc_gradient #(
  parameter int VoxWidth = 16,
  parameter int TagWidth = 1,
  localparam int GW = VoxWidth + 1
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic [4:0]          bits_i,   // the data's r, 8 .. VoxWidth
  input  logic                valid_i,
  output logic                ready_o,
  input  logic [24*GW-1:0]    grad_i,
  input  logic [7:0]          fx_i,
  input  logic [7:0]          fy_i,
  input  logic [7:0]          fz_i,
  input  logic [TagWidth-1:0] tag_i,
  output logic                valid_o,
  input  logic                ready_i,
  output logic [3*GW-1:0]     grad_o,   // x at [0 +: GW], y, z above
  output logic [14:0]         dir_o,
  output logic [7:0]          mag_o,
  output logic [TagWidth-1:0] tag_o
);
  logic [2:0]          comp_valid, comp_ready;
  logic [3*GW-1:0]     comp;
  logic [TagWidth-1:0] comp_tag;
  logic                idx_ready;

  for (genvar c = 0; c < 3; c++) begin : g_comp
    logic [8*GW-1:0] corners;
    for (genvar k = 0; k < 8; k++) begin : g_k
      assign corners[k*GW +: GW] = grad_i[(3*k+c)*GW +: GW];
    end
    logic [TagWidth-1:0] tag;
    vrc_rc_interp #(
      .VoxWidth(GW),
      .Signed  (1),
      .TagWidth(TagWidth)
    ) u_interp (
      .clk_i  (clk_i),
      .rst_ni (rst_ni),
      .valid_i(valid_i),
      .ready_o(comp_ready[c]),
      .vox_i  (corners),
      .fx_i   (fx_i),
      .fy_i   (fy_i),
      .fz_i   (fz_i),
      .tag_i  (tag_i),
      .valid_o(comp_valid[c]),
      .ready_i(idx_ready),
      .value_o(comp[c*GW +: GW]),
      .tag_o  (tag)
    );
    if (c == 0) begin : g_tag
      assign comp_tag = tag;
    end else begin : g_notag
      // The three run in lockstep: component 0's tag and handshake stand
      // for all three.
      logic [TagWidth-1:0] unused_tag;
      assign unused_tag = tag;
    end
  end
  assign ready_o = comp_ready[0];
  logic [1:0] unused_lockstep;
  assign unused_lockstep = {comp_valid[2] ^ comp_valid[1], comp_ready[2] ^ comp_ready[1]};

  vrc_rc_gidx #(
    .GW      (GW),
    .TagWidth(TagWidth)
  ) u_gidx (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .bits_i (bits_i),
    .valid_i(comp_valid[0]),
    .ready_o(idx_ready),
    .grad_i (comp),
    .tag_i  (comp_tag),
    .valid_o(valid_o),
    .ready_i(ready_i),
    .dir_o  (dir_o),
    .mag_o  (mag_o),
    .grad_o (grad_o),
    .tag_o  (tag_o)
  );
endmodule : vrc_rc_gradient
