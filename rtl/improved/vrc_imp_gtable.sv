// SPDX-License-Identifier: MIT
// The improved board's gradient-opacity table (docs/DATAPATH.md): 256 bytes
// Fg, 0..128, indexed by the magnitude index M. On chip, not in SRAM: both
// banks already give every clock of a sample period to the colour table,
// the reflectance map and the pixel writer, and 256 bytes are one small RAM
// (a block or distributed RAM on the FPGA). The host writes it through
// IMP_REG_GOPAC while the board is idle; a write above 128 stores 128, so
// that a' <= a holds whatever the host sends. The read is synchronous: the
// sequencer addresses it one clock before the sample's lookup.
module vrc_imp_gtable (
  input  logic       clk_i,
  input  logic       we_i,
  input  logic [7:0] waddr_i,
  input  logic [7:0] wdata_i,
  input  logic       re_i,
  input  logic [7:0] raddr_i,
  output logic [7:0] rdata_o
);
  logic [7:0] mem_q [256];
  logic [7:0] rdata_q, stored;

  assign stored = (wdata_i > 8'd128) ? 8'd128 : wdata_i;

  // No reset: the host fills every entry before it enables the table.
  always_ff @(posedge clk_i) begin
    if (we_i) mem_q[waddr_i] <= stored;
  end

  always_ff @(posedge clk_i) begin
    if (re_i) rdata_q <= mem_q[raddr_i];
  end

  assign rdata_o = rdata_q;
endmodule : vrc_imp_gtable
