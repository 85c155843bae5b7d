// SPDX-License-Identifier: MIT
// The ray-casting core's trilinear interpolator (rtl/raycast/vrc_rc_interp.sv)
// against docs/DATAPATH.md "The trilinear value" written as the contract
// writes it: the eight products wx_a wy_b wz_c vol[a][b][c] summed, + 2^23,
// >> 24 (an arithmetic shift for signed data). Every voxel and every weight
// symbolic; any stall pattern. The reference is taken when a sample enters
// (valid_i && ready_o) and carried three accepted clocks, as the pipeline
// carries the sample; when valid_o is high, value_o and tag_o must be the
// reference's. Read by scripts/formal_raycast.sh; -DVRC_REF_WRONG drops the
// reference's rounding constant (the proof must then fail).
module vrc_rc_interp_formal #(
  parameter int unsigned VoxWidth = 16,
  parameter int unsigned Signed   = 0
) (
  input logic                  clk_i,
  input logic                  rst_ni,
  input logic                  valid_i,
  input logic                  ready_i,
  input logic [8*VoxWidth-1:0] vox_i,
  input logic [7:0]            fx_i,
  input logic [7:0]            fy_i,
  input logic [7:0]            fz_i,
  input logic [3:0]            tag_i
);
  logic                ready, valid;
  logic [VoxWidth-1:0] value;
  logic [3:0]          tag;
  vrc_rc_interp #(
    .VoxWidth(VoxWidth),
    .Signed  (Signed),
    .TagWidth(4)
  ) u_dut (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .valid_i(valid_i),
    .ready_o(ready),
    .vox_i  (vox_i),
    .fx_i   (fx_i),
    .fy_i   (fy_i),
    .fz_i   (fz_i),
    .tag_i  (tag_i),
    .valid_o(valid),
    .ready_i(ready_i),
    .value_o(value),
    .tag_o  (tag)
  );

  // The contract's value, in 64-bit signed arithmetic.
  logic signed [63:0] wx0, wx1, wy0, wy1, wz0, wz1, total, shifted;
  logic signed [63:0] v0, v1, v2, v3, v4, v5, v6, v7;
  logic [8*64-1:0]    v;
  assign wx1 = 64'(fx_i);
  assign wy1 = 64'(fy_i);
  assign wz1 = 64'(fz_i);
  assign wx0 = 64'sd256 - wx1;
  assign wy0 = 64'sd256 - wy1;
  assign wz0 = 64'sd256 - wz1;
  for (genvar k = 0; k < 8; k++) begin : g_v
    if (Signed != 0) begin : g_s
      assign v[k*64 +: 64] = 64'($signed(vox_i[k*VoxWidth +: VoxWidth]));
    end else begin : g_u
      assign v[k*64 +: 64] = 64'(vox_i[k*VoxWidth +: VoxWidth]);
    end
  end
  assign {v7, v6, v5, v4, v3, v2, v1, v0} = v;
  assign total = wx0 * wy0 * wz0 * v0 + wx1 * wy0 * wz0 * v1
               + wx0 * wy1 * wz0 * v2 + wx1 * wy1 * wz0 * v3
               + wx0 * wy0 * wz1 * v4 + wx1 * wy0 * wz1 * v5
               + wx0 * wy1 * wz1 * v6 + wx1 * wy1 * wz1 * v7;
`ifdef VRC_REF_WRONG
  assign shifted = total >>> 24;
`else
  assign shifted = (total + 64'sd8388608) >>> 24;
`endif

  logic [VoxWidth-1:0] ref0_q, ref1_q, ref2_q;
  logic [3:0]          tag0_q, tag1_q, tag2_q;
  logic                in0_q, in1_q, in2_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      in0_q <= 1'b0;
      in1_q <= 1'b0;
      in2_q <= 1'b0;
    end else if (ready) begin
      in0_q <= valid_i;
      in1_q <= in0_q;
      in2_q <= in1_q;
    end
  end
  always_ff @(posedge clk_i) begin
    if (ready) begin
      ref0_q <= shifted[VoxWidth-1:0];
      tag0_q <= tag_i;
      ref1_q <= ref0_q;
      tag1_q <= tag0_q;
      ref2_q <= ref1_q;
      tag2_q <= tag1_q;
    end
  end

`ifdef FORMAL
  always_comb begin
    if ($initstate) assume (!rst_ni);
    if (rst_ni) begin
      assert (valid == in2_q);
      assert (ready == (!valid || ready_i));
      if (valid) begin
        assert (value == ref2_q);
        assert (tag == tag2_q);
      end
    end
  end
`endif
endmodule : vrc_rc_interp_formal
