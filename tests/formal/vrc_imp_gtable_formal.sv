// SPDX-License-Identifier: MIT
// vrc_imp_gtable's one computation, the clamp of what the host writes
// (docs/DATAPATH.md "The gradient-opacity table": Fg is 0 to 128, which the
// shading proof S2 of tests/formal/vrc_shade_formal.sv takes as its domain).
// scripts/formal.sh (group SHADE, S3) runs BMC over three clocks from an
// arbitrary state (no reset: the table's contents are free): at clock 0 the
// host writes any byte d at any address k, at clock 1 it reads k (writing
// anything elsewhere), and at clock 2 the read data is d clamped to 128,
// written here by its bits (d above 128 is bit 7 with a low bit set) where
// the RTL compares d > 128.
module vrc_imp_gtable_formal (
  input logic       clk_i,
  input logic       we_i,
  input logic [7:0] waddr_i,
  input logic [7:0] wdata_i,
  input logic       re_i,
  input logic [7:0] raddr_i
);
  logic [7:0] rdata;
  vrc_imp_gtable u_dut (
    .clk_i  (clk_i),
    .we_i   (we_i),
    .waddr_i(waddr_i),
    .wdata_i(wdata_i),
    .re_i   (re_i),
    .raddr_i(raddr_i),
    .rdata_o(rdata)
  );
`ifdef FORMAL
  logic [1:0] step_q = 2'd0;
  logic [7:0] k_q, d_q, clamped;
  always_ff @(posedge clk_i) begin
    if (step_q != 2'd3) step_q <= step_q + 2'd1;
    if (step_q == 2'd0) begin
      k_q <= waddr_i;
      d_q <= wdata_i;
    end
  end
  assign clamped = (d_q[7] && d_q[6:0] != 7'd0) ? 8'b1000_0000 : d_q;
  always_comb begin
    if (step_q == 2'd0) assume (we_i);
    if (step_q == 2'd1) assume (re_i && raddr_i == k_q && !(we_i && waddr_i == k_q));
    if (step_q == 2'd2) assert (rdata == clamped);
  end
`endif
endmodule : vrc_imp_gtable_formal
