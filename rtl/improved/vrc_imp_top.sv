// SPDX-License-Identifier: MIT
// The improved coprocessor of the paper's conclusions: voxels arrive in bus
// bursts, two a word, through a FIFO; the table lives in bank A, the image in
// bank B; the host reads the image back in one burst at the end. The same
// pins as vrc_top, and the same datapath (rtl/vrc_datapath.sv, unchanged),
// with a shading stage before it (vrc_imp_stream: the reflectance map in
// bank B, the gradient-opacity table on chip) and the MIP/MinIP modes.
module vrc_imp_top #(
  parameter int AccWidth  = 12,
  parameter int FifoDepth = 64
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic [19:0] bus_addr_i,
  input  logic [31:0] bus_wdata_i,
  input  logic        bus_we_i,
  input  logic        bus_re_i,
  output logic [31:0] bus_rdata_o,
  output logic        bus_ready_o,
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
  input  logic [15:0] sram_b_dq_i
`ifdef VRC_FAULT
  ,
  // Simulation only (the checked flavour): the datapath's accumulator fault
  // masks, as vrc_top's, the shading stage's ({a', R'}, {Fd, Fs}) and
  // m's (MIP / MinIP); the sequencer's strobes that a board counts samples
  // by (vrc_imp_stream: a sample's HI, a sample taken). sim/board_imp.h.
  input  logic [4*AccWidth-1:0] fault_xor_i,
  input  logic [4*AccWidth-1:0] fault_set_i,
  input  logic [4*AccWidth-1:0] fault_clr_i,
  input  logic [31:0]           fault_shade_xor_i,
  input  logic [15:0]           fault_m_xor_i,
  output logic                  fault_hi_o,
  output logic                  fault_take_o
`endif
);
  logic                round, start, busy;
  logic [14:0]         start_pix, pix_idx;
  logic [16:0]         ray_len;
  logic                fifo_push, fifo_full, fifo_pop, fifo_empty;
  logic [39:0]         fifo_wdata, fifo_rdata;
  logic                reflect, gopac, fg_we, fg_re, refl_req;
  logic [1:0]          mode;
  logic [15:0]         refl_zero, pix_m;
  logic [7:0]          fg_waddr, fg_wdata, fg_raddr, fg;
  logic [13:0]         refl_addr;
  logic                win_req, win_we, win_bank, win_busy, win_rvalid;
  logic [15:0]         win_addr;
  logic [31:0]         win_wdata, win_rdata;
  logic                lut_req;
  logic [16:0]         lut_addr;
  logic                dp_en, dp_clear, seq_clear;
  logic [31:0]         dp_entry, count;
  logic                pix_we, pix_busy;
  logic [63:0]         pix_data;
  logic [AccWidth-1:0] acc_a, acc_r, acc_g, acc_b;
  logic                unused_sat, unused_opaque;

  vrc_imp_bus_if #(
    .AccWidth(AccWidth)
  ) u_bus_if (
    .clk_i       (clk_i),
    .rst_ni      (rst_ni),
    .bus_addr_i  (bus_addr_i),
    .bus_wdata_i (bus_wdata_i),
    .bus_we_i    (bus_we_i),
    .bus_re_i    (bus_re_i),
    .bus_rdata_o (bus_rdata_o),
    .bus_ready_o (bus_ready_o),
    .round_o     (round),
    .start_o     (start),
    .start_pix_o (start_pix),
    .ray_len_o   (ray_len),
    .reflect_o   (reflect),
    .gopac_o     (gopac),
    .mode_o      (mode),
    .refl_zero_o (refl_zero),
    .fg_we_o     (fg_we),
    .fg_waddr_o  (fg_waddr),
    .fg_wdata_o  (fg_wdata),
    .fifo_push_o (fifo_push),
    .fifo_wdata_o(fifo_wdata),
    .fifo_full_i (fifo_full),
    .win_req_o   (win_req),
    .win_we_o    (win_we),
    .win_bank_o  (win_bank),
    .win_addr_o  (win_addr),
    .win_wdata_o (win_wdata),
    .win_busy_i  (win_busy),
    .win_rvalid_i(win_rvalid),
    .win_rdata_i (win_rdata),
    .busy_i      (busy),
    .count_i     (count),
    .pix_idx_i   (pix_idx),
    .acc_a_i     (acc_a),
    .acc_r_i     (acc_r),
    .acc_g_i     (acc_g),
    .acc_b_i     (acc_b)
  );

  vrc_imp_fifo #(
    .Width(40),
    .Depth(FifoDepth)
  ) u_fifo (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .push_i (fifo_push),
    .wdata_i(fifo_wdata),
    .full_o (fifo_full),
    .pop_i  (fifo_pop),
    .rdata_o(fifo_rdata),
    .empty_o(fifo_empty)
  );

  vrc_imp_stream #(
    .AccWidth(AccWidth)
  ) u_stream (
    .clk_i       (clk_i),
    .rst_ni      (rst_ni),
    .start_i     (start),
    .ray_len_i   (ray_len),
    .round_i     (round),
    .reflect_i   (reflect),
    .gopac_i     (gopac),
    .mode_i      (mode),
    .refl_zero_i (refl_zero),
    .fifo_rdata_i(fifo_rdata),
    .fifo_empty_i(fifo_empty),
    .fifo_pop_o  (fifo_pop),
    .lut_req_o   (lut_req),
    .lut_addr_o  (lut_addr),
    .lut_dq_i    (sram_a_dq_i),
    .refl_req_o  (refl_req),
    .refl_addr_o (refl_addr),
    .refl_dq_i   (sram_b_dq_i),
    .fg_re_o     (fg_re),
    .fg_raddr_o  (fg_raddr),
    .fg_i        (fg),
    .dp_en_o     (dp_en),
    .dp_entry_o  (dp_entry),
    .dp_clear_o  (seq_clear),
    .acc_a_i     (acc_a),
    .acc_r_i     (acc_r),
    .acc_g_i     (acc_g),
    .acc_b_i     (acc_b),
    .pix_busy_i  (pix_busy),
    .pix_we_o    (pix_we),
    .pix_data_o  (pix_data),
    .pix_m_o     (pix_m),
    .busy_o      (busy),
    .count_o     (count)
`ifdef VRC_FAULT
    ,
    .fault_shade_xor_i(fault_shade_xor_i),
    .fault_m_xor_i    (fault_m_xor_i),
    .fault_hi_o       (fault_hi_o),
    .fault_take_o     (fault_take_o)
`endif
  );

  vrc_imp_gtable u_gtable (
    .clk_i  (clk_i),
    .we_i   (fg_we),
    .waddr_i(fg_waddr),
    .wdata_i(fg_wdata),
    .re_i   (fg_re),
    .raddr_i(fg_raddr),
    .rdata_o(fg)
  );

  vrc_imp_sram_if u_sram_if (
    .clk_i         (clk_i),
    .rst_ni        (rst_ni),
    .lut_req_i     (lut_req),
    .lut_addr_i    (lut_addr),
    .start_i       (start),
    .start_pix_i   (start_pix),
    .pix_we_i      (pix_we),
    .pix_data_i    (pix_data),
    .pix_m_i       (pix_m),
    .pix_mip_i     (mode != vrc_pkg::IMP_MODE_COMPOSITE),
    .pix_busy_o    (pix_busy),
    .pix_idx_o     (pix_idx),
    .refl_req_i    (refl_req),
    .refl_addr_i   (refl_addr),
    .win_req_i     (win_req),
    .win_we_i      (win_we),
    .win_bank_i    (win_bank),
    .win_addr_i    (win_addr),
    .win_wdata_i   (win_wdata),
    .win_busy_o    (win_busy),
    .win_rvalid_o  (win_rvalid),
    .win_rdata_o   (win_rdata),
    .sram_a_addr_o (sram_a_addr_o),
    .sram_a_ce_no  (sram_a_ce_no),
    .sram_a_oe_no  (sram_a_oe_no),
    .sram_a_we_no  (sram_a_we_no),
    .sram_a_dq_o   (sram_a_dq_o),
    .sram_a_dq_oe_o(sram_a_dq_oe_o),
    .sram_a_dq_i   (sram_a_dq_i),
    .sram_b_addr_o (sram_b_addr_o),
    .sram_b_ce_no  (sram_b_ce_no),
    .sram_b_oe_no  (sram_b_oe_no),
    .sram_b_we_no  (sram_b_we_no),
    .sram_b_dq_o   (sram_b_dq_o),
    .sram_b_dq_oe_o(sram_b_dq_oe_o),
    .sram_b_dq_i   (sram_b_dq_i)
  );

  assign dp_clear = start | seq_clear;

  vrc_datapath #(
    .AccWidth(AccWidth)
  ) u_datapath (
    .clk_i   (clk_i),
    .rst_ni  (rst_ni),
    .clear_i (dp_clear),
    .en_i    (dp_en),
    .entry_i (dp_entry),
    .round_i (round),
    .acc_a_o (acc_a),
    .acc_r_o (acc_r),
    .acc_g_o (acc_g),
    .acc_b_o (acc_b),
    .sat_o   (unused_sat),
    .opaque_o(unused_opaque)
`ifdef VRC_FAULT
    ,
    .fault_xor_i(fault_xor_i),
    .fault_set_i(fault_set_i),
    .fault_clr_i(fault_clr_i)
`endif
  );
endmodule : vrc_imp_top
