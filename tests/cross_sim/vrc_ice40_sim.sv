// SPDX-License-Identifier: MIT
// Behavioural stand-ins for the two iCE40 primitives vrc_rc_fpga_up5k
// instantiates, for simulating it (tests/cross_sim/vrc_rc_fpga_cov_top.sv;
// Yosys's own /usr/share/yosys/ice40/cells_sim.v leaves SB_HFOSC without a
// clock). They follow the iCE40 Technology Library's description of the
// primitives for what the wrapper uses of them, and refuse the rest:
//
//   SB_HFOSC  the 48 MHz oscillator divided by CLKHF_DIV. Its clock is the
//             testbench's clk_i (vrc_rc_fpga_cov_top.clk_i, an upward
//             reference), so the bench's clock is CLKHF, already divided;
//             CLKHFEN and CLKHFPU must be 1 (the wrapper ties them).
//   SB_IO     PIN_TYPE[5:2] = 4'b0100 (PIN_OUTPUT_DDR: D_OUT_0 registered at
//             the rising OUTPUT_CLK edge and driven while OUTPUT_CLK is high,
//             D_OUT_1 registered at the falling edge and driven while it is
//             low) or 4'b1010 (PIN_OUTPUT_TRISTATE: D_OUT_0 driven while
//             OUTPUT_ENABLE, else high impedance); PIN_TYPE[1:0] = 2'b01
//             (PIN_INPUT: D_IN_0 is the pin, not registered). PULLUP 0.
module SB_HFOSC #(
  parameter string CLKHF_DIV = "0b00"
) (
  input  logic CLKHFPU,
  input  logic CLKHFEN,
  output logic CLKHF
);
  assign CLKHF = vrc_rc_fpga_cov_top.clk_i;
  logic unused_ok;
  assign unused_ok = ^{CLKHFPU, CLKHFEN};
  initial begin
    if (CLKHF_DIV != "0b01") $fatal(1, "SB_HFOSC stand-in: only CLKHF_DIV 0b01 (48 / 2 MHz)");
  end
endmodule

module SB_IO #(
  parameter logic [5:0] PIN_TYPE = 6'b0000_00,
  parameter logic       PULLUP   = 1'b0
) (
  inout  wire  PACKAGE_PIN,
  input  logic OUTPUT_CLK,
  input  logic CLOCK_ENABLE,
  input  logic OUTPUT_ENABLE,
  input  logic D_OUT_0,
  input  logic D_OUT_1,
  output logic D_IN_0
);
  initial begin
    if (PIN_TYPE != 6'b0100_01 && PIN_TYPE != 6'b1010_01)
      $fatal(1, "SB_IO stand-in: PIN_TYPE %b is not modelled", PIN_TYPE);
    if (PULLUP != 1'b0) $fatal(1, "SB_IO stand-in: PULLUP is not modelled");
  end
  assign D_IN_0 = PACKAGE_PIN;
  if (PIN_TYPE[5:2] == 4'b0100) begin : g_ddr
    logic q0, q1;  // 0 at configuration, as the flip-flops above (no initial value: PROCASSINIT)
    always_ff @(posedge OUTPUT_CLK) if (CLOCK_ENABLE) q0 <= D_OUT_0;
    always_ff @(negedge OUTPUT_CLK) if (CLOCK_ENABLE) q1 <= D_OUT_1;
    assign PACKAGE_PIN = OUTPUT_CLK ? q0 : q1;
    logic unused_oe;
    assign unused_oe = OUTPUT_ENABLE;
  end else begin : g_tristate
    assign PACKAGE_PIN = OUTPUT_ENABLE ? D_OUT_0 : 1'bz;
    logic unused_clk;
    assign unused_clk = ^{OUTPUT_CLK, CLOCK_ENABLE, D_OUT_1};
  end
endmodule
