// SPDX-License-Identifier: MIT
// The map table of the ray-casting pipeline on the FPGA (vrc_rc_fpga_pipe):
// 2^TableBits entries of 32 bits, a << 24 | R << 16 | G << 8 | B (docs/
// DATAPATH.md "The map table"), one port: a write, or a read whose word
// comes out the clock after. Written so that Yosys `synth_ice40 -spram` puts
// it into the UP5K's single-port SB_SPRAM256KA (16K x 16 each: TableBits = 14
// takes 2, 15 takes 4), and into SB_RAM40_4K without -spram (TableBits = 8:
// 2 block RAMs). The read data holds while no read is made.
module vrc_rc_fpga_table #(
  parameter int TableBits = 15
) (
  input  logic                 clk_i,
  input  logic                 we_i,
  input  logic                 re_i,
  input  logic [TableBits-1:0] addr_i,
  input  logic [31:0]          wdata_i,
  output logic [31:0]          rdata_o
);
  logic [31:0] mem [1 << TableBits];

  always_ff @(posedge clk_i) begin
    if (we_i) begin
      mem[addr_i] <= wdata_i;
    end else if (re_i) begin
      rdata_o <= mem[addr_i];
    end
  end
endmodule
