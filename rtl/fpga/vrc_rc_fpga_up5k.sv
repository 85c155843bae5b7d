// SPDX-License-Identifier: MIT
// The ray-casting pipeline (vrc_rc_fpga_pipe) on an iCE40 UltraPlus UP5K
// (SG48): the on-chip 48 MHz oscillator divided by 2 as its clock, a
// power-on reset, the SDRAM's data pins as tristate SB_IO and its clock
// forwarded through a DDR SB_IO (inverted, so that commands and data the
// pipeline launches on a rising edge are stable at the SDRAM's). The SG48
// has 39 IOs: 4 for the host's SPI and 35 for the SDRAM, so CKE, CS_n and
// DQM have no pins (the board ties CKE high, CS_n and DQM low; the
// controller drives them constant after its power-up sequence, and A10
// carries the precharge-all). constraints/up5k_sg48_sdram.pcf is the pin
// map, a plausible one, not a board's.
module vrc_rc_fpga_up5k #(
  parameter int AccWidth = 12,
  parameter int VoxWidth = 16,
  parameter int Part     = 0   // vrc_rc_fpga_pipe's: 0 whole, 1 back end, 2 front end
) (
  input  logic        spi_sck_i,
  input  logic        spi_cs_ni,
  input  logic        spi_mosi_i,
  output logic        spi_miso_o,
  output logic        sdram_clk_o,
  output logic        sdram_ras_no,
  output logic        sdram_cas_no,
  output logic        sdram_we_no,
  output logic [1:0]  sdram_ba_o,
  output logic [12:0] sdram_a_o,
  inout  wire  [15:0] sdram_dq_io
);
  logic clk;
  SB_HFOSC #(.CLKHF_DIV("0b01")) u_osc (  // 48 MHz / 2 = 24 MHz
    .CLKHFPU(1'b1), .CLKHFEN(1'b1), .CLKHF(clk));

  // Reset: held for 2^8 clocks after configuration (the iCE40's flip-flops
  // are 0 when the device has been configured, so the counter needs no
  // initial value), released through a flip-flop of its own, so that the
  // pipeline's asynchronous reset comes from a register and not from a gate
  // on the counter's bits (Verilator 5.050's SYNCASYNCNET).
  logic [7:0] por_q;
  logic       rst_q;
  logic       rst_n;
  always_ff @(posedge clk) begin
    if (!(&por_q)) por_q <= por_q + 8'd1;
    rst_q <= &por_q;
  end
  assign rst_n = rst_q;

  logic [15:0] dq_o, dq_i;
  logic        dq_oe, cke, cs_n;
  logic [1:0]  dqm;

  vrc_rc_fpga_pipe #(
    .AccWidth(AccWidth), .VoxWidth(VoxWidth), .TableBits(15), .OB(4),
    .ClkPeriodPs(41667), .Part(Part)
  ) u_pipe (
    .clk_i(clk), .rst_ni(rst_n),
    .spi_sck_i, .spi_cs_ni, .spi_mosi_i, .spi_miso_o,
    .sdram_cke_o(cke), .sdram_cs_no(cs_n), .sdram_ras_no, .sdram_cas_no,
    .sdram_we_no, .sdram_ba_o, .sdram_a_o, .sdram_dqm_o(dqm),
    .sdram_dq_o(dq_o), .sdram_dq_oe_o(dq_oe), .sdram_dq_i(dq_i));

  SB_IO #(.PIN_TYPE(6'b0100_01)) u_clk_io (  // DDR output: low, then high
    .PACKAGE_PIN(sdram_clk_o), .OUTPUT_CLK(clk), .CLOCK_ENABLE(1'b1),
    .D_OUT_0(1'b0), .D_OUT_1(1'b1));

  for (genvar i = 0; i < 16; i++) begin : g_dq
    SB_IO #(.PIN_TYPE(6'b1010_01), .PULLUP(1'b0)) u_io (
      .PACKAGE_PIN(sdram_dq_io[i]), .OUTPUT_ENABLE(dq_oe),
      .D_OUT_0(dq_o[i]), .D_IN_0(dq_i[i]));
  end

  logic unused_ok;
  assign unused_ok = ^{cke, cs_n, dqm};
endmodule
