// SPDX-License-Identifier: MIT
// The ray-casting pipeline's FPGA build under simulation (make coverage's
// rc_fpga harness, CTest verif_rc_fpga; tests/cross_sim/rc_fpga_main.cc):
// three vrc_rc_fpga_up5k, as `make fpga-raycast` synthesises them, with the
// iCE40 primitives' stand-ins (vrc_ice40_sim.sv), one of each Part: 0 the
// whole pipeline, 1 the back end (host-written beats), 2 the front end (the
// signature). Index p of every vector is Part p's. Each has its own SPI pins
// and SDRAM pins; the bench's C++ SDRAM chip (sim/sdram/sdram.h) answers
// parts 0 and 1 through sdram_dq_i / sdram_dq_oe_i, resolved with the
// FPGA's SB_IO on one tristate net, whose value sdram_dq_o is. The pins the
// SG48 lacks are tied as the board ties them (CKE high, CS_n and DQM low).
module vrc_rc_fpga_cov_top #(
  parameter int AccWidth = 12
) (
  input  logic             clk_i,   // the oscillator's CLKHF (SB_HFOSC)
  input  logic [2:0]       spi_sck_i,
  input  logic [2:0]       spi_cs_ni,
  input  logic [2:0]       spi_mosi_i,
  output logic [2:0]       spi_miso_o,
  output logic [2:0]       sdram_clk_o,
  output logic [2:0]       sdram_cke_o,
  output logic [2:0]       sdram_cs_no,
  output logic [2:0]       sdram_ras_no,
  output logic [2:0]       sdram_cas_no,
  output logic [2:0]       sdram_we_no,
  output logic [2:0][1:0]  sdram_ba_o,
  output logic [2:0][12:0] sdram_a_o,
  output logic [2:0][1:0]  sdram_dqm_o,
  output logic [2:0][15:0] sdram_dq_o,     // the DQ net
  output logic [2:0]       sdram_dq_oe_o,  // the FPGA drives DQ
  input  logic [2:0][15:0] sdram_dq_i,     // the chip's DQ ...
  input  logic [2:0]       sdram_dq_oe_i   // ... while it drives them
);
  for (genvar p = 0; p < 3; p++) begin : g_part
    wire [15:0] dq;
    assign dq = sdram_dq_oe_i[p] ? sdram_dq_i[p] : 16'bz;
    vrc_rc_fpga_up5k #(.AccWidth(AccWidth), .VoxWidth(16), .Part(p)) u_fpga (
      .spi_sck_i(spi_sck_i[p]), .spi_cs_ni(spi_cs_ni[p]), .spi_mosi_i(spi_mosi_i[p]),
      .spi_miso_o(spi_miso_o[p]), .sdram_clk_o(sdram_clk_o[p]),
      .sdram_ras_no(sdram_ras_no[p]), .sdram_cas_no(sdram_cas_no[p]),
      .sdram_we_no(sdram_we_no[p]), .sdram_ba_o(sdram_ba_o[p]), .sdram_a_o(sdram_a_o[p]),
      .sdram_dq_io(dq));
    assign sdram_dq_o[p]    = dq;
    assign sdram_dq_oe_o[p] = u_fpga.dq_oe;
    assign sdram_cke_o[p]   = 1'b1;
    assign sdram_cs_no[p]   = 1'b0;
    assign sdram_dqm_o[p]   = 2'b00;
  end
endmodule
