// SPDX-License-Identifier: MIT
// vrc_rc_top for renders (the ray-casting core's render flavour,
// sim/board_rc.h): one eval() a clock, as sim/tick/vrc_tick_top.svh does for
// the single core. Every change of tick_i is one rising edge of the core's
// clock (tick_i XOR the tick last seen at an edge), which falls again in the
// same evaluation. The bus's ready and read data are shown as they were just
// before the edge (two registers take them at it); every other pin is the
// core's own. The SDRAM's and SRAM's pins are the core's registers, so the
// board reads them after the edge as the chips see them until the next one.
// Simulation only, never synthesised; the board's test
// RcRtl.TheRenderFlavourGivesTheCheckedOnesClocksAndImages holds it to the
// checked flavour's two evaluations a clock.
module vrc_rc_top_tick #(
  parameter int AccWidth = 12
) (
  input  logic        tick_i,
  input  logic        rst_ni,
  input  logic [19:0] bus_addr_i,
  input  logic [31:0] bus_wdata_i,
  input  logic        bus_we_i,
  input  logic        bus_re_i,
  output logic [31:0] bus_rdata_o,   // bus_rdata as it was just before the last edge
  output logic        bus_ready_o,   // bus_ready as it was just before the last edge
  output logic [16:0] sram_a_addr_o,
  output logic        sram_a_ce_no,
  output logic        sram_a_oe_no,
  output logic        sram_a_we_no,
  output logic [15:0] sram_a_dq_o,
  output logic        sram_a_dq_oe_o,
  input  logic [15:0] sram_a_dq_i,
  output logic [16:0] sram_b_addr_o,
  output logic        sram_b_ce_no,
  output logic        sram_b_oe_no,
  output logic        sram_b_we_no,
  output logic [15:0] sram_b_dq_o,
  output logic        sram_b_dq_oe_o,
  input  logic [15:0] sram_b_dq_i,
  output logic        sdram_cke_o,
  output logic        sdram_cs_no,
  output logic        sdram_ras_no,
  output logic        sdram_cas_no,
  output logic        sdram_we_no,
  output logic [1:0]  sdram_ba_o,
  output logic [12:0] sdram_a_o,
  output logic [1:0]  sdram_dqm_o,
  output logic [15:0] sdram_dq_o,
  output logic        sdram_dq_oe_o,
  input  logic [15:0] sdram_dq_i
);
  logic        seen_q;
  logic        clk;
  logic [31:0] rdata;
  logic        ready;

  assign clk = tick_i ^ seen_q;

  // With tick_i low at the first evaluation the clock starts low, so the
  // first change of tick_i is an edge (a random initial value could lose
  // it, and with it the board's clock-for-clock match: the SDRAM's refresh
  // phase moves).
  // (Verilator 5.050 calls an initial value of a flop MULTIDRIVEN; it is
  // the power-up value here, nothing drives it after time 0.)
  /* verilator lint_off MULTIDRIVEN */
  initial seen_q = 1'b0;

  always_ff @(posedge clk) begin
    seen_q      <= tick_i;
    bus_rdata_o <= rdata;
    bus_ready_o <= ready;
  end
  /* verilator lint_on MULTIDRIVEN */

  // The core's test ports (faults, probes): tied off, a render has none.
  /* verilator lint_off UNUSEDSIGNAL */
  logic                  unused_take;
  logic [15:0]           unused_pix;
  logic [31:0]           unused_entry;
  logic [4*AccWidth-1:0] unused_acc;
  /* verilator lint_on UNUSEDSIGNAL */

  vrc_rc_top #(
    .AccWidth(AccWidth)
  ) u_core (
    .clk_i(clk),
    .rst_ni,
    .bus_addr_i,
    .bus_wdata_i,
    .bus_we_i,
    .bus_re_i,
    .bus_rdata_o(rdata),
    .bus_ready_o(ready),
    .sram_a_addr_o,
    .sram_a_ce_no,
    .sram_a_oe_no,
    .sram_a_we_no,
    .sram_a_dq_o,
    .sram_a_dq_oe_o,
    .sram_a_dq_i,
    .sram_b_addr_o,
    .sram_b_ce_no,
    .sram_b_oe_no,
    .sram_b_we_no,
    .sram_b_dq_o,
    .sram_b_dq_oe_o,
    .sram_b_dq_i,
    .sdram_cke_o,
    .sdram_cs_no,
    .sdram_ras_no,
    .sdram_cas_no,
    .sdram_we_no,
    .sdram_ba_o,
    .sdram_a_o,
    .sdram_dqm_o,
    .sdram_dq_o,
    .sdram_dq_oe_o,
    .sdram_dq_i,
    .fault_reg_i(4'd0),
    .fault_kind_i(2'd0),
    .fault_bit_i(8'd0),
    .probe_take_o(unused_take),
    .probe_pix_o(unused_pix),
    .probe_entry_o(unused_entry),
    .probe_acc_o(unused_acc)
  );
endmodule
