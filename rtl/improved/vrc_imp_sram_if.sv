// SPDX-License-Identifier: MIT
// The improved board's SRAM: bank A (chips a and R, 128K x 16) holds the
// 64K x 32-bit table as two words an entry; bank B (chips G and B) holds the
// image, four 16-bit words a pixel (R, G, B, A at full accumulator width), so
// 32K pixels a pass; in MIP/MinIP eight words a pixel (R, G, B, A, m, 0 and
// two not written), 16K pixels a pass. The banks are independent: the table
// is read every clock while finished pixels are written to the other bank.
//
// Shading puts the reflectance map in bank B's top 16K words (0x1c000 +
// direction index; entry 16384 is a register), so a shading pass has at most
// 28K pixels. Its read takes bank B in a shaded sample's HI clock; the pixel
// writer waits that clock out, so it needs 8 clocks a pixel while the
// sequencer needs 2 a sample: rays of 4 samples or more still follow
// without a gap.
//
// The host window reaches either bank one 32-bit word at a time (two 16-bit
// SRAM words, high half first); the bus interface starts it only when the
// sequencer and the pixel writer are idle. Every pin comes from registers.
module vrc_imp_sram_if (
  input  logic        clk_i,
  input  logic        rst_ni,
  // LUT reads from the sequencer.
  input  logic        lut_req_i,
  input  logic [16:0] lut_addr_i,
  // Pixel writer: START sets the first pixel, each strobe writes one pixel.
  input  logic        start_i,
  input  logic [14:0] start_pix_i,
  input  logic        pix_we_i,
  input  logic [63:0] pix_data_i,
  input  logic [15:0] pix_m_i,
  input  logic        pix_mip_i,    // eight words a pixel: R, G, B, A, m, 0
  output logic        pix_busy_o,
  output logic [14:0] pix_idx_o,
  // Reflectance reads from the sequencer (bank B word 0x1c000 + addr).
  input  logic        refl_req_i,
  input  logic [13:0] refl_addr_i,
  // Host window: bank 0 = A (table), 1 = B (image); word = 32-bit word index.
  input  logic        win_req_i,
  input  logic        win_we_i,
  input  logic        win_bank_i,
  input  logic [15:0] win_addr_i,
  input  logic [31:0] win_wdata_i,
  output logic        win_busy_o,
  output logic        win_rvalid_o,
  output logic [31:0] win_rdata_o,
  // Bank A.
  output logic [16:0] sram_a_addr_o,
  output logic        sram_a_ce_no,
  output logic        sram_a_oe_no,
  output logic        sram_a_we_no,
  output logic [15:0] sram_a_dq_o,
  output logic        sram_a_dq_oe_o,
  input  logic [15:0] sram_a_dq_i,
  // Bank B.
  output logic [16:0] sram_b_addr_o,
  output logic        sram_b_ce_no,
  output logic        sram_b_oe_no,
  output logic        sram_b_we_no,
  output logic [15:0] sram_b_dq_o,
  output logic        sram_b_dq_oe_o,
  input  logic [15:0] sram_b_dq_i
);
  typedef enum logic [1:0] {
    WinIdle = 2'd0,
    WinHi   = 2'd1,
    WinLo   = 2'd2,
    WinDone = 2'd3
  } win_e;

  win_e        win_d, win_q;
  logic        wbank_q, wwe_q;
  logic [15:0] waddr_q, whi_q, wlo_q;
  logic [31:0] wdata_q;
  logic        win_active, win_a, win_b;
  logic [16:0] win_sram_addr;
  logic [15:0] win_dq_o;
  logic [15:0] win_dq_i;

  logic        pix_busy_q, pix_go, pix_last;
  logic [2:0]  pix_cnt_q;
  logic [14:0] pix_idx_q;
  logic [63:0] pix_q;
  logic [15:0] pix_m_q;
  logic [15:0] pix_word;
  logic [16:0] pix_addr;

  always_comb begin
    win_d = win_q;
    case (win_q)
      WinIdle: if (win_req_i) win_d = WinHi;
      WinHi:   win_d = WinLo;
      WinLo: begin
        if (wwe_q) begin
          win_d = WinIdle;
        end else begin
          win_d = WinDone;
        end
      end
      default: win_d = WinIdle;
    endcase
  end

  assign win_active    = (win_q == WinHi) || (win_q == WinLo);
  assign win_a         = win_active && !wbank_q;
  assign win_b         = win_active && wbank_q;
  assign win_sram_addr = {waddr_q, win_q == WinLo};
  assign win_dq_o      = (win_q == WinLo) ? wdata_q[15:0] : wdata_q[31:16];
  assign win_dq_i      = wbank_q ? sram_b_dq_i : sram_a_dq_i;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      win_q   <= WinIdle;
      wbank_q <= 1'b0;
      wwe_q   <= 1'b0;
      waddr_q <= '0;
      wdata_q <= '0;
      whi_q   <= '0;
      wlo_q   <= '0;
    end else begin
      win_q <= win_d;
      if (win_q == WinIdle && win_req_i) begin
        wbank_q <= win_bank_i;
        wwe_q   <= win_we_i;
        waddr_q <= win_addr_i;
        wdata_q <= win_wdata_i;
      end
      if (win_q == WinHi) whi_q <= win_dq_i;
      if (win_q == WinLo) wlo_q <= win_dq_i;
`ifdef VRC_ASSERT
      assert (!(lut_req_i && win_a)) else $error("vrc_imp_sram_if: LUT read during a window access");
      assert (!(pix_busy_q && win_b)) else $error("vrc_imp_sram_if: pixel write during a window access");
      assert (!(refl_req_i && win_b)) else $error("vrc_imp_sram_if: reflectance read during a window access");
      assert (!(pix_we_i && pix_busy_q)) else $error("vrc_imp_sram_if: pixel strobe while busy");
`endif
    end
  end

  assign win_busy_o   = (win_q != WinIdle);
  assign win_rvalid_o = (win_q == WinDone);
  assign win_rdata_o  = {whi_q, wlo_q};

  // The pixel writer: four clocks a pixel on bank B (six in MIP/MinIP),
  // each waiting while a reflectance read has the bank.
  assign pix_go   = pix_busy_q && !refl_req_i;
  assign pix_last = (pix_cnt_q == (pix_mip_i ? 3'd5 : 3'd3));
  assign pix_addr = pix_mip_i ? {pix_idx_q[13:0], pix_cnt_q} : {pix_idx_q, pix_cnt_q[1:0]};

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      pix_busy_q <= 1'b0;
      pix_cnt_q  <= '0;
      pix_idx_q  <= '0;
      pix_q      <= '0;
      pix_m_q    <= '0;
    end else begin
      if (start_i) begin
        pix_idx_q <= start_pix_i;
      end else if (pix_go && pix_last) begin
        pix_idx_q <= pix_idx_q + 15'd1;
      end
      if (pix_we_i) begin
        pix_q      <= pix_data_i;
        pix_m_q    <= pix_m_i;
        pix_busy_q <= 1'b1;
        pix_cnt_q  <= '0;
      end else if (pix_go) begin
        pix_cnt_q <= pix_cnt_q + 3'd1;
        if (pix_last) pix_busy_q <= 1'b0;
      end
    end
  end

  always_comb begin
    case (pix_cnt_q)
      3'd0:    pix_word = pix_q[63:48];
      3'd1:    pix_word = pix_q[47:32];
      3'd2:    pix_word = pix_q[31:16];
      3'd3:    pix_word = pix_q[15:0];
      3'd4:    pix_word = pix_m_q;
      default: pix_word = 16'd0;
    endcase
  end

  assign pix_busy_o = pix_busy_q;
  assign pix_idx_o  = pix_idx_q;

  // Bank A: the window when it is active, else the sequencer's LUT read.
  assign sram_a_addr_o  = win_a ? win_sram_addr : lut_addr_i;
  assign sram_a_ce_no   = !(win_a || lut_req_i);
  assign sram_a_oe_no   = !(win_a ? !wwe_q : lut_req_i);
  assign sram_a_we_no   = !(win_a && wwe_q);
  assign sram_a_dq_o    = win_dq_o;
  assign sram_a_dq_oe_o = win_a && wwe_q;

  // Bank B: the window when it is active, else a reflectance read, else
  // the pixel writer.
  assign sram_b_addr_o  = win_b ? win_sram_addr :
                          refl_req_i ? {3'b111, refl_addr_i} : pix_addr;
  assign sram_b_ce_no   = !(win_b || refl_req_i || pix_busy_q);
  assign sram_b_oe_no   = !(win_b ? !wwe_q : refl_req_i);
  assign sram_b_we_no   = !(win_b ? wwe_q : pix_go);
  assign sram_b_dq_o    = win_b ? win_dq_o : pix_word;
  assign sram_b_dq_oe_o = win_b ? wwe_q : pix_go;
endmodule : vrc_imp_sram_if
