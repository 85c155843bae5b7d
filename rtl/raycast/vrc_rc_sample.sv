// SPDX-License-Identifier: MIT
// A sample's value and, with the gradient on, its gradient's two table
// addresses (docs/DATAPATH.md "The trilinear value", "Shading"), from the
// voxel cache's cells in the order vrc_rc_cells asks for them:
//
//   gradient off  each cell is a sample: its 8 corners to vrc_rc_interp
//   gradient on   seven cells a sample: the corners (cell 0) and the voxels
//                 beyond them on each axis (cells 1 .. 6, vrc_rc_cells'
//                 order) are gathered, vrc_rc_cdiff takes the corners'
//                 central differences as the seventh arrives, then
//                 vrc_rc_interp (the value, 3 clocks) and vrc_rc_gradient
//                 (the gradient's direction and magnitude indices, 23) in
//                 series, the value riding on the gradient's tag
//
// bits_i (the data's r, 8 .. 16) and grad_i are held for a frame. One
// sample a clock without the gradient; with it one a sample's seventh cell.
// dir_o and mag_o mean nothing with the gradient off.
module vrc_rc_sample #(
  parameter int TagWidth = 1
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic                grad_i,
  input  logic [4:0]          bits_i,
  input  logic                in_valid_i,
  output logic                in_ready_o,
  input  logic [127:0]        in_vox_i,    // the cell's corners, 16 bits each
  input  logic [2:0]          in_idx_i,    // the cell's index (vrc_rc_cells)
  input  logic [2:0]          in_last_i,   // x0 == N - 1 per axis
  input  logic [23:0]         in_frac_i,   // fx low
  input  logic [TagWidth-1:0] in_tag_i,
  output logic                out_valid_o,
  input  logic                out_ready_i,
  output logic [15:0]         value_o,
  output logic [14:0]         dir_o,
  output logic [7:0]          mag_o,
  output logic [TagWidth-1:0] tag_o
);
  localparam int GW = 17;
  localparam int IW = 24 * GW + 24 + TagWidth;  // the interpolator's tag

  // --- gathering the seven cells -------------------------------------------
  // Four corners of the cell on one side of one axis, at vrc_rc_cdiff's
  // index (the other two axes' bits, the lower axis first): side
  // [64 (2 axis + s) +: 64], s = 0 the minus side.
  logic [383:0] sides;
  for (genvar ax = 0; ax < 3; ax++) begin : g_side_axis
    for (genvar sd = 0; sd < 2; sd++) begin : g_side
      for (genvar j = 0; j < 4; j++) begin : g_corner
        localparam int K = ax == 0 ? sd + 2 * j
                         : (ax == 1 ? (j & 1) + 2 * sd + 4 * (j >> 1) : j + 4 * sd);
        assign sides[64 * (2 * ax + sd) + 16 * j +: 16] = in_vox_i[16 * K +: 16];
      end
    end
  end

  logic [127:0] core_q;
  logic [63:0]  xm_q, xp_q, ym_q, yp_q, zm_q;
  logic         seventh, gather;
  assign seventh = in_idx_i == 3'd6;
  assign gather  = grad_i && !seventh;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      core_q <= '0;
      xm_q <= '0;
      xp_q <= '0;
      ym_q <= '0;
      yp_q <= '0;
      zm_q <= '0;
    end else if (in_valid_i && gather) begin
      unique case (in_idx_i)
        3'd0: core_q <= in_vox_i;
        3'd1: xm_q <= sides[0 +: 64];
        3'd2: xp_q <= sides[64 +: 64];
        3'd3: ym_q <= sides[128 +: 64];
        3'd4: yp_q <= sides[192 +: 64];
        default: zm_q <= sides[256 +: 64];
      endcase
    end
  end

  logic [24*GW-1:0] corner_grad;
  vrc_rc_cdiff #(.VoxWidth(16)) u_cdiff (
    .core_i(core_q), .xm_i(xm_q), .xp_i(xp_q), .ym_i(ym_q), .yp_i(yp_q), .zm_i(zm_q),
    .zp_i(sides[320 +: 64]), .last_i(in_last_i), .grad_o(corner_grad));

  // --- the value --------------------------------------------------------
  logic          iv_valid, iv_ready, io_valid, io_ready;
  logic [15:0]   io_value;
  logic [IW-1:0] io_tag;
  assign iv_valid   = in_valid_i && !gather;
  assign in_ready_o = gather || iv_ready;
  vrc_rc_interp #(.VoxWidth(16), .Signed(0), .TagWidth(IW)) u_interp (
    .clk_i, .rst_ni, .valid_i(iv_valid), .ready_o(iv_ready),
    .vox_i(grad_i ? core_q : in_vox_i), .fx_i(in_frac_i[0 +: 8]), .fy_i(in_frac_i[8 +: 8]),
    .fz_i(in_frac_i[16 +: 8]), .tag_i({corner_grad, in_frac_i, in_tag_i}), .valid_o(io_valid),
    .ready_i(io_ready), .value_o(io_value), .tag_o(io_tag));

  // --- the gradient -----------------------------------------------------
  logic                   g_valid, g_ready;
  logic [16+TagWidth-1:0] g_tag;
  logic [3*GW-1:0]        unused_g;
  logic [23:0]            io_frac;
  assign io_frac = io_tag[TagWidth +: 24];
  vrc_rc_gradient #(.VoxWidth(16), .TagWidth(16 + TagWidth)) u_gradient (
    .clk_i, .rst_ni, .bits_i, .valid_i(grad_i && io_valid), .ready_o(g_ready),
    .grad_i(io_tag[TagWidth + 24 +: 24 * GW]), .fx_i(io_frac[0 +: 8]), .fy_i(io_frac[8 +: 8]),
    .fz_i(io_frac[16 +: 8]), .tag_i({io_value, io_tag[0 +: TagWidth]}), .valid_o(g_valid),
    .ready_i(grad_i && out_ready_i), .grad_o(unused_g), .dir_o(dir_o), .mag_o(mag_o),
    .tag_o(g_tag));

  assign io_ready    = grad_i ? g_ready : out_ready_i;
  assign out_valid_o = grad_i ? g_valid : io_valid;
  assign value_o     = grad_i ? g_tag[TagWidth +: 16] : io_value;
  assign tag_o       = grad_i ? g_tag[0 +: TagWidth] : io_tag[0 +: TagWidth];

  logic unused_ok;
  assign unused_ok = ^unused_g;
endmodule : vrc_rc_sample
