// SPDX-License-Identifier: MIT
// One bank of the voxel cache (vrc_rc_cache.sv): a simple dual-port RAM,
// one synchronous read and one write a clock, as iCE40 block RAM
// (SB_RAM40_4K, 256 x 16 each) implements it. The read returns the word at
// the address of the clock before; the cache never reads an address in the
// clock it writes it.
module vrc_rc_cache_ram #(
  parameter int Width = 16,
  parameter int Depth = 512
) (
  input  logic                     clk_i,
  input  logic                     we_i,
  input  logic [$clog2(Depth)-1:0] waddr_i,
  input  logic [Width-1:0]         wdata_i,
  input  logic [$clog2(Depth)-1:0] raddr_i,
  output logic [Width-1:0]         rdata_o
);
  logic [Width-1:0] mem [Depth];

  always_ff @(posedge clk_i) begin
    if (we_i) mem[waddr_i] <= wdata_i;
    rdata_o <= mem[raddr_i];
  end
endmodule
