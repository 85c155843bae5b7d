// SPDX-License-Identifier: MIT
// The improved board's host bus interface (docs/BOARD.md has the map). Beside
// the registers it decodes a FIFO region, where every word of a burst pushes
// two voxels, a shaded FIFO region, where every two words push one shaded
// sample, and a window into each SRAM bank, where the host uploads the
// table and reads the image back in one burst. A transfer completes on the
// rising edge where its strobe and ready are both high; FIFO writes wait only
// while the FIFO is full, STATUS reads never wait, everything else waits
// until the board has finished all the samples it was given.
//
// A FIFO entry is 40 bits: {1'b0, 6'b0, single, word} for plain voxels
// (single: only word[15:0] holds one), {1'b1, M, dir, value} for a shaded
// sample. The shaded region takes a sample as two words at consecutive word
// addresses: the even one dir << 16 | value (latched), the odd one M in
// bits 7:0, which pushes the entry.
module vrc_imp_bus_if #(
  parameter int AccWidth = 12
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic [19:0]         bus_addr_i,
  input  logic [31:0]         bus_wdata_i,
  input  logic                bus_we_i,
  input  logic                bus_re_i,
  output logic [31:0]         bus_rdata_o,
  output logic                bus_ready_o,
  // Control.
  output logic                round_o,
  output logic                start_o,
  output logic [14:0]         start_pix_o,
  output logic [16:0]         ray_len_o,
  // Shading and modes (vrc_pkg IMP_REG_SHADE, _MODE, _GOPAC, _REFL_ZERO).
  output logic                reflect_o,
  output logic                gopac_o,
  output logic [1:0]          mode_o,
  output logic [15:0]         refl_zero_o,
  output logic                fg_we_o,
  output logic [7:0]          fg_waddr_o,
  output logic [7:0]          fg_wdata_o,
  // Voxel FIFO.
  output logic                fifo_push_o,
  output logic [39:0]         fifo_wdata_o,
  input  logic                fifo_full_i,
  // SRAM window.
  output logic                win_req_o,
  output logic                win_we_o,
  output logic                win_bank_o,
  output logic [15:0]         win_addr_o,
  output logic [31:0]         win_wdata_o,
  input  logic                win_busy_i,
  input  logic                win_rvalid_i,
  input  logic [31:0]         win_rdata_i,
  // Status and results.
  input  logic                busy_i,
  input  logic [31:0]         count_i,
  input  logic [14:0]         pix_idx_i,
  input  logic [AccWidth-1:0] acc_a_i,
  input  logic [AccWidth-1:0] acc_r_i,
  input  logic [AccWidth-1:0] acc_g_i,
  input  logic [AccWidth-1:0] acc_b_i
);
  // Offsets, STATUS bits and the ID word: rtl/vrc_pkg.sv.
  localparam logic [4:0]  ID_BITS    = AccWidth[4:0];

  logic        is_win, is_fifo, is_sfifo, is_reg, is_voxel1, is_status, reg_we;
  logic        sfifo_push;
  logic [5:0]  idx;
  logic        round_q, reflect_q, gopac_q;
  logic [1:0]  mode_q;
  logic [15:0] refl_zero_q;
  logic [30:0] sword_q;
  logic [16:0] ray_len_q;
  logic [31:0] reg_rdata;

  assign is_win    = bus_addr_i[19];
  assign is_fifo   = (bus_addr_i[19:17] == 3'b010);
  assign is_sfifo  = (bus_addr_i[19:17] == 3'b011);
  assign is_reg    = (bus_addr_i[19:8] == '0);
  assign idx       = bus_addr_i[7:2];
  assign is_voxel1 = is_reg && (idx == vrc_pkg::IMP_REG_VOXEL1);
  assign is_status = is_reg && (idx == vrc_pkg::REG_STATUS);

  assign win_req_o   = is_win && (bus_we_i || bus_re_i) && !busy_i && !win_busy_i;
  assign win_we_o    = bus_we_i;
  assign win_bank_o  = bus_addr_i[18];
  assign win_addr_o  = bus_addr_i[17:2];
  assign win_wdata_o = bus_wdata_i;

  assign sfifo_push   = is_sfifo && bus_addr_i[2];
  assign fifo_push_o  = bus_we_i && (is_fifo || is_voxel1 || sfifo_push) && !fifo_full_i;
  assign fifo_wdata_o = sfifo_push ? {1'b1, bus_wdata_i[7:0], sword_q} :
                        {7'b0, is_voxel1, is_voxel1 ? {16'b0, bus_wdata_i[15:0]} : bus_wdata_i};

  always_comb begin
    if (is_win) begin
      bus_ready_o = bus_we_i ? win_req_o : (bus_re_i && win_rvalid_i);
    end else if (bus_we_i && (is_fifo || is_voxel1 || sfifo_push)) begin
      bus_ready_o = !fifo_full_i;
    end else if (bus_we_i && is_sfifo) begin
      bus_ready_o = 1'b1;
    end else if (bus_re_i && is_status) begin
      bus_ready_o = 1'b1;
    end else begin
      bus_ready_o = !busy_i;
    end
  end

  assign reg_we      = bus_we_i && bus_ready_o && is_reg;
  assign start_o     = reg_we && (idx == vrc_pkg::IMP_REG_START);
  assign start_pix_o = bus_wdata_i[14:0];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      round_q     <= 1'b0;
      ray_len_q   <= 17'd1;
      reflect_q   <= 1'b0;
      gopac_q     <= 1'b0;
      mode_q      <= vrc_pkg::IMP_MODE_COMPOSITE;
      refl_zero_q <= 16'h8000;
      sword_q     <= '0;
    end else begin
      if (reg_we && idx == vrc_pkg::REG_CTRL) round_q <= bus_wdata_i[0];
      if (reg_we && idx == vrc_pkg::IMP_REG_RAY_LEN) ray_len_q <= bus_wdata_i[16:0];
      if (reg_we && idx == vrc_pkg::IMP_REG_SHADE) begin
        reflect_q <= bus_wdata_i[vrc_pkg::IMP_SHADE_REFLECT];
        gopac_q   <= bus_wdata_i[vrc_pkg::IMP_SHADE_GOPAC];
      end
      if (reg_we && idx == vrc_pkg::IMP_REG_MODE) mode_q <= bus_wdata_i[1:0];
      if (reg_we && idx == vrc_pkg::IMP_REG_REFL_ZERO) refl_zero_q <= bus_wdata_i[15:0];
      if (bus_we_i && is_sfifo && !bus_addr_i[2]) sword_q <= bus_wdata_i[30:0];
    end
  end

  assign round_o     = round_q;
  assign ray_len_o   = ray_len_q;
  assign reflect_o   = reflect_q;
  assign gopac_o     = gopac_q;
  assign mode_o      = mode_q;
  assign refl_zero_o = refl_zero_q;
  assign fg_we_o     = reg_we && (idx == vrc_pkg::IMP_REG_GOPAC);
  assign fg_waddr_o  = bus_wdata_i[15:8];
  assign fg_wdata_o  = bus_wdata_i[7:0];

  always_comb begin
    reg_rdata = '0;
    case (idx)
      vrc_pkg::REG_ID:      reg_rdata = {vrc_pkg::ID_MAGIC, vrc_pkg::IMP_ID_VERSION, 3'b0, ID_BITS};
      vrc_pkg::REG_CTRL:    reg_rdata = {31'b0, round_q};
      vrc_pkg::REG_STATUS: begin
        reg_rdata[vrc_pkg::IMP_STATUS_BUSY] = busy_i;
        reg_rdata[vrc_pkg::IMP_STATUS_FIFO_FULL] = fifo_full_i;
        reg_rdata[vrc_pkg::IMP_STATUS_WIN_BUSY] = win_busy_i;
      end
      vrc_pkg::IMP_REG_RAY_LEN: reg_rdata = {15'b0, ray_len_q};
      vrc_pkg::REG_ACC_RG:  reg_rdata = {16'(acc_r_i), 16'(acc_g_i)};
      vrc_pkg::REG_ACC_BA:  reg_rdata = {16'(acc_b_i), 16'(acc_a_i)};
      vrc_pkg::REG_SAMPLES: reg_rdata = count_i;
      vrc_pkg::IMP_REG_PIXEL:   reg_rdata = {17'b0, pix_idx_i};
      vrc_pkg::IMP_REG_SHADE: begin
        reg_rdata[vrc_pkg::IMP_SHADE_REFLECT] = reflect_q;
        reg_rdata[vrc_pkg::IMP_SHADE_GOPAC] = gopac_q;
      end
      vrc_pkg::IMP_REG_MODE:      reg_rdata = {30'b0, mode_q};
      vrc_pkg::IMP_REG_REFL_ZERO: reg_rdata = {16'b0, refl_zero_q};
      default:     reg_rdata = '0;
    endcase
    if (is_win) begin
      bus_rdata_o = win_rdata_i;
    end else if (is_reg) begin
      bus_rdata_o = reg_rdata;
    end else begin
      bus_rdata_o = '0;
    end
  end

  logic unused_addr;
  assign unused_addr = ^bus_addr_i[1:0] ^ ^bus_wdata_i[31:17];
endmodule : vrc_imp_bus_if
