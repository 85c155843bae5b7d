// SPDX-License-Identifier: MIT
// The cells a sample asks the voxel cache for (docs/RAYCAST.md "Gradient",
// "The core wired"): its own cell (x0, y0, z0) alone, or, with the gradient
// on (grad_i, held for a frame), the seven cells whose corners hold the 32
// voxels of its corners' central differences, one a clock, in this order:
//
//   0  (x0, y0, z0)                      the corners (the value, core_i)
//   1  (max(x0 - 1, 0), y0, z0)          its a = 0 corners: xm_i
//   2  (min(x0 + 1, N - 1), y0, z0)      its a = 1 corners: xp_i (x0 + 2, clamped)
//   3, 4  the same on y                  ym_i, yp_i
//   5, 6  the same on z                  zm_i, zp_i
//
// Each request is clamped into the volume, so the cache's own clamp of its
// far corner (x1 = min(x0 + 1, N - 1)) gives exactly the voxel vrc_rc_cdiff
// wants. The sample is taken (in_ready_o) with its last cell. The payload
// goes out with the cell's index (3 bits) and the sample's last_o flags
// (x0 == N - 1 per axis) beside it: {payload, last, index}.
module vrc_rc_cells #(
  parameter int CoordWidth   = 9,
  parameter int PayloadWidth = 1
) (
  input  logic                    grad_i,
  input  logic [3*CoordWidth-1:0] dim_last_i,  // N - 1 per axis, x low
  input  logic                    in_valid_i,
  output logic                    in_ready_o,
  input  logic [3*CoordWidth-1:0] in_cell_i,   // x0 low
  input  logic [PayloadWidth-1:0] in_payload_i,
  output logic                    out_valid_o,
  input  logic                    out_ready_i,
  output logic [3*CoordWidth-1:0] out_cell_o,
  output logic [PayloadWidth+5:0] out_payload_o,
  input  logic                    clk_i,
  input  logic                    rst_ni
);
  localparam int CW = CoordWidth;
  logic [2:0] idx_q;
  logic [2:0] last;
  logic       final_cell;

  for (genvar a = 0; a < 3; a++) begin : g_axis
    logic [CW-1:0] c, n1, lo, hi;
    assign c  = in_cell_i[CW*a +: CW];
    assign n1 = dim_last_i[CW*a +: CW];
    assign last[a] = c == n1;
    assign lo = c == '0 ? c : c - 1'b1;
    assign hi = c >= n1 ? n1 : c + 1'b1;
    always_comb begin
      out_cell_o[CW*a +: CW] = c;
      if (idx_q == 3'(2 * a + 1)) out_cell_o[CW*a +: CW] = lo;
      if (idx_q == 3'(2 * a + 2)) out_cell_o[CW*a +: CW] = hi;
    end
  end

  assign final_cell    = !grad_i || idx_q == 3'd6;
  assign out_valid_o   = in_valid_i;
  assign in_ready_o    = out_ready_i && final_cell;
  assign out_payload_o = {in_payload_i, last, idx_q};

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      idx_q <= '0;
    end else if (in_valid_i && out_ready_i) begin
      idx_q <= final_cell ? 3'd0 : idx_q + 3'd1;
    end
  end
endmodule : vrc_rc_cells
