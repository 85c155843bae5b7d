// SPDX-License-Identifier: MIT
// The occupancy map of the ray-casting core's empty-space skipping
// (docs/RAYCAST.md "Volume layout and voxel cache"): one bit a block of
// 8 x 8 x 8 voxels, 1 where the software's exact skipping skips every sample
// whose floor corner lies in that block (ViewSkip::Skip, host/core/
// view_rays.h: the block and its + neighbours on each axis all transparent
// over their value ranges under the current map table). The host computes
// the bits for each map table and writes them here (host/core/
// volume_layout.h, OccupancyWords), 16 a word: bit i of word w is block
// 16 w + i, block (bx, by, bz) being bx + 2^OB by + 2^(2 OB) bz.
//
// A query gives a sample's floor corner (x0, y0, z0); skip_o answers it the
// clock after (a block RAM read). 2^(3 OB) bits: OB = 4 (1 block RAM)
// covers volumes up to 128 voxels an axis, OB = 5 (8) up to 256.
module vrc_rc_cache_occ #(
  parameter int CoordWidth = 9,
  parameter int OB         = 5
) (
  input  logic                    clk_i,
  input  logic                    rst_ni,
  // Host writes, one 16-bit word a clock.
  input  logic                    wr_valid_i,
  input  logic [3*OB-5:0]         wr_addr_i,
  input  logic [15:0]             wr_data_i,
  // Query: skip_o, the clock after q_valid_i, is the bit of the cell's block.
  input  logic                    q_valid_i,
  input  logic [CoordWidth-1:0]   q_x0_i,
  input  logic [CoordWidth-1:0]   q_y0_i,
  input  logic [CoordWidth-1:0]   q_z0_i,
  output logic                    skip_valid_o,
  output logic                    skip_o
);
  localparam int Words = 1 << (3 * OB - 4);
  logic [3*OB-1:0] bit_index;
  assign bit_index = {q_z0_i[OB+2:3], q_y0_i[OB+2:3], q_x0_i[OB+2:3]};

  logic [15:0] word;
  logic [3:0]  sel_q;
  logic        valid_q;
  vrc_rc_cache_ram #(.Width(16), .Depth(Words)) u_map (
    .clk_i, .we_i(wr_valid_i), .waddr_i(wr_addr_i), .wdata_i(wr_data_i),
    .raddr_i(bit_index[3*OB-1:4]), .rdata_o(word));
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      sel_q <= '0;
      valid_q <= 1'b0;
    end else begin
      sel_q <= bit_index[3:0];
      valid_q <= q_valid_i;
    end
  end
  assign skip_o = word[sel_q];
  assign skip_valid_o = valid_q;

  // Voxel bits within a block, and coordinates beyond the map's reach.
  logic unused_ok;
  assign unused_ok = ^{q_x0_i[2:0], q_y0_i[2:0], q_z0_i[2:0],
                       q_x0_i[CoordWidth-1:OB+3], q_y0_i[CoordWidth-1:OB+3],
                       q_z0_i[CoordWidth-1:OB+3]};
endmodule
