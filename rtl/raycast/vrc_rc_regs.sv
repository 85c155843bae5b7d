// SPDX-License-Identifier: MIT
// The ray-casting core's bus side (docs/BOARD.md "--core raycast",
// rtl/raycast/vrc_rc_pkg.sv): the frame's registers, STATUS with its sticky
// protocol error, the volume's burst upload into SDRAM, the occupancy map's
// words, the gradient-opacity table's (RC_GOPAC), SHADE and REFL_ZERO, and
// the host's window into the board SRAM (the table, the reflectance map,
// the image, MIP's values).
//
// A write that would change what a running frame reads (a register, the
// table, the gradient-opacity table, the occupancy map, the upload), a SHADE
// word of mode 3 or r outside 8 .. 16, a START while a frame runs or
// before the SDRAM is up, an image of more than vrc_rc_pkg::RC_PIXELS pixels
// (RC_PIXELS_SHADED with the reflectance map, RC_PIXELS_VALUES with the
// values), an upload
// address not a multiple of 8 or past the SDRAM, upload data without a good
// address, and a write to a read-only or unknown register are refused: the
// access completes, nothing changes and STATUS.PROTO_ERR is set until the
// host writes 1 to it. A window read while a frame runs reads 0, refused
// the same way. A read of WAIT waits while a frame runs, then reads STATUS:
// the frame's end without polling (an interrupt on the real board).
//
// Upload: UPLOAD names the next burst's word; each bus word to the RC_UPLOAD
// window carries two 16-bit words (bits 15:0 first); every fourth goes to
// the SDRAM as one 8-word write burst and UPLOAD advances by 8. Moving
// UPLOAD in the middle of a burst drops the words so far (an error).
module vrc_rc_regs #(
  parameter int AccWidth = 12
) (
  input  logic         clk_i,
  input  logic         rst_ni,
  // The local bus.
  input  logic [19:0]  bus_addr_i,
  input  logic [31:0]  bus_wdata_i,
  input  logic         bus_we_i,
  input  logic         bus_re_i,
  output logic [31:0]  bus_rdata_o,
  output logic         bus_ready_o,
  // The frame's registers.
  output logic         round_o,
  output logic         skip_o,
  output logic [16:0]  stop_at_o,
  output logic [14:0]  width_o,
  output logic [14:0]  height_o,
  output logic [29:0]  dims_o,        // N per axis, 10 bits each (x low)
  output logic [47:0]  box_lo_o,
  output logic [47:0]  box_hi_o,
  output logic [53:0]  u_o,
  output logic [53:0]  v_o,
  output logic [53:0]  d_o,
  output logic [19:0]  u_lo_o,
  output logic [19:0]  v_lo_o,
  output logic [19:0]  k_lo_o,
  output logic [19:0]  k_hi_o,
  // Shading and the modes (SHADE, REFL_ZERO), and the gradient-opacity
  // table's writes.
  output logic         refl_en_o,
  output logic         gop_en_o,
  output logic [1:0]   mode_o,
  output logic         values_o,
  output logic [4:0]   bits_o,
  output logic [15:0]  refl_zero_o,
  output logic         fg_we_o,
  output logic [7:0]   fg_waddr_o,
  output logic [7:0]   fg_wdata_o,
  // The frame: start_o one clock; frame_i high while it runs.
  output logic         start_o,
  input  logic         frame_i,
  input  logic [31:0]  cnt_cycles_i,
  input  logic [31:0]  cnt_samples_i,
  input  logic [31:0]  cnt_misses_i,
  input  logic [31:0]  cnt_bursts_i,
  input  logic [31:0]  cnt_beats_i,
  input  logic         done_set_i,     // the frame ended this clock
  input  logic         cache_err_i,
  input  logic         sdram_err_i,
  output logic         sdram_err_clr_o,
  // Upload: one write burst at a time to the SDRAM controller.
  input  logic         init_done_i,
  output logic         up_valid_o,
  input  logic         up_ready_i,
  output logic [23:0]  up_addr_o,
  output logic [127:0] up_data_o,
  // Occupancy map words.
  output logic         occ_we_o,
  output logic [10:0]  occ_addr_o,
  output logic [15:0]  occ_data_o,
  // The SRAM window (only while no frame runs): one access a request.
  output logic         win_req_o,
  output logic         win_we_o,
  output logic [16:0]  win_addr_o,
  output logic [31:0]  win_wdata_o,
  input  logic [31:0]  win_rdata_i,    // the SRAM's data pins {A, B}, the clock after win_req_o
  output logic         proto_err_o
);
  // Address decode: the SRAM window (bit 19), the upload (18), the
  // occupancy map (17), else the register page.
  logic in_win, in_up, in_occ, in_reg, in_gop;
  logic [5:0] reg_idx;
  assign in_win  = bus_addr_i[19];
  assign in_up   = !bus_addr_i[19] && bus_addr_i[18];
  assign in_occ  = bus_addr_i[19:17] == 3'b001;
  // The gradient-opacity table: 256 words from RC_GOPAC.
  assign in_gop  = bus_addr_i[19:16] == 4'b0001 && bus_addr_i[15:10] == '0;
  assign in_reg  = bus_addr_i[19:17] == 3'b000 && !in_gop;
  assign reg_idx = bus_addr_i[7:2];
  logic reg_page;  // the register page proper: nothing above bit 7
  assign reg_page = in_reg && bus_addr_i[16:8] == '0;

  logic        round_q, skip_q;
  logic [16:0] stop_at_q;
  logic [14:0] width_q, height_q;
  logic [29:0] dims_q;
  logic [47:0] box_lo_q, box_hi_q;
  logic [53:0] u_q, v_q, d_q;
  logic [19:0] u_lo_q, v_lo_q, k_lo_q, k_hi_q;
  logic [12:0] shade_q;
  logic [15:0] refl_zero_q;
  logic [23:0] up_addr_q;
  logic        up_ok_q, up_full_q;
  logic [1:0]  up_cnt_q;
  logic [127:0] up_buf_q;
  logic        done_q, perr_q, cache_err_q;

  // The window read: request, the SRAM answers, the word on the bus.
  typedef enum logic [1:0] { WinIdle, WinWait, WinData } win_e;
  win_e win_q;
  logic [31:0] win_data_q;

  // What a write to the register page is.
  logic wr, rd;
  assign wr = bus_we_i && bus_ready_o;
  assign rd = bus_re_i && bus_ready_o;

  logic [29:0] pixels;
  assign pixels = 30'(width_q) * 30'(height_q);
  // The most pixels of the frame SHADE asks for: the reflectance map and
  // the values take SRAM words above the image's.
  logic [29:0] max_pixels;
  assign max_pixels = shade_q[vrc_rc_pkg::RC_SHADE_VALUES] ? 30'(vrc_rc_pkg::RC_PIXELS_VALUES)
                    : shade_q[vrc_rc_pkg::RC_SHADE_REFL]   ? 30'(vrc_rc_pkg::RC_PIXELS_SHADED)
                    : 30'(vrc_rc_pkg::RC_PIXELS);
  // A SHADE word it can run: a mode of 0 .. 2, r of 8 .. 16.
  logic [4:0] w_bits;
  logic       shade_ok;
  assign w_bits   = bus_wdata_i[vrc_rc_pkg::RC_SHADE_BITS +: 5];
  assign shade_ok = bus_wdata_i[vrc_rc_pkg::RC_SHADE_MODE +: 2] != 2'd3 && w_bits >= 5'd8 &&
                    w_bits <= 5'd16 && bus_wdata_i[31:13] == '0 && bus_wdata_i[7:5] == '0;

  // Continuous assignments, not always_comb blocks with a default then an
  // override: under Icarus 11 such a block's output changes twice each
  // time it runs, and two of them woke each other in zero time at START
  // (docs/VERIFICATION.md).
  logic reg_writable;
  assign reg_writable =
      reg_page && (reg_idx == vrc_rc_pkg::RC_REG_CTRL || reg_idx == vrc_rc_pkg::RC_REG_STATUS ||
                   reg_idx == vrc_rc_pkg::RC_REG_START || reg_idx == vrc_rc_pkg::RC_REG_STOP_AT ||
                   reg_idx == vrc_rc_pkg::RC_REG_SIZE || reg_idx == vrc_rc_pkg::RC_REG_UPLOAD ||
                   reg_idx == vrc_rc_pkg::RC_REG_SHADE ||
                   reg_idx == vrc_rc_pkg::RC_REG_REFL_ZERO ||
                   (reg_idx >= vrc_rc_pkg::RC_REG_DIM_X &&
                    reg_idx <= vrc_rc_pkg::RC_REG_U_LO + 6'd3));

  // Whether a write is refused (PROTO_ERR), decided as it is taken.
  logic refuse, refuse_reg;
  logic [24:0] up_next;
  assign up_next = {1'b0, up_addr_q} + 25'd8;
  assign refuse_reg =
      !reg_writable ? 1'b1
    : reg_idx == vrc_rc_pkg::RC_REG_STATUS ? 1'b0
    : reg_idx == vrc_rc_pkg::RC_REG_START ?
        frame_i || !init_done_i || pixels == '0 || pixels > max_pixels || up_cnt_q != 2'd0
    : reg_idx == vrc_rc_pkg::RC_REG_SHADE ? frame_i || !shade_ok
    : reg_idx == vrc_rc_pkg::RC_REG_UPLOAD ?
        frame_i || bus_wdata_i[2:0] != 3'd0 || bus_wdata_i[31:24] != 8'd0
    : frame_i;
  assign refuse = in_reg ? refuse_reg
                : in_occ ? frame_i || bus_addr_i[16:13] != 4'd0
                : in_up  ? frame_i || !up_ok_q
                : frame_i;  // in_gop and the rest

  // Ready: the register page and a refused access at once; an upload word
  // once the burst buffer has room; START once the last burst is in SDRAM;
  // a window write at once, a window read when its word is here.
  assign bus_ready_o =
      (bus_re_i && in_win && !frame_i) ? win_q == WinData
    : (bus_we_i && in_up && !refuse) ? !up_full_q
    : (bus_we_i && in_reg && reg_idx == vrc_rc_pkg::RC_REG_START && !refuse) ? !up_full_q
    : (bus_re_i && reg_page && reg_idx == vrc_rc_pkg::RC_REG_WAIT) ? !frame_i
    : 1'b1;

  // Register reads.
  logic [31:0]  reg_rdata;
  logic [161:0] basis;
  logic [79:0]  ranges;
  assign basis  = {d_q, v_q, u_q};
  assign ranges = {k_hi_q, k_lo_q, v_lo_q, u_lo_q};
  always_comb begin
    reg_rdata = '0;
    if (reg_idx >= vrc_rc_pkg::RC_REG_DIM_X && reg_idx < vrc_rc_pkg::RC_REG_DIM_X + 6'd3) begin
      reg_rdata = 32'(dims_q[10 * (reg_idx - vrc_rc_pkg::RC_REG_DIM_X) +: 10]);
    end else if (reg_idx >= vrc_rc_pkg::RC_REG_BOX_X && reg_idx < vrc_rc_pkg::RC_REG_BOX_X + 6'd3) begin
      reg_rdata = {box_hi_q[16 * (reg_idx - vrc_rc_pkg::RC_REG_BOX_X) +: 16],
                   box_lo_q[16 * (reg_idx - vrc_rc_pkg::RC_REG_BOX_X) +: 16]};
    end else if (reg_idx >= vrc_rc_pkg::RC_REG_U_X && reg_idx < vrc_rc_pkg::RC_REG_U_X + 6'd9) begin
      reg_rdata = 32'($signed(basis[18 * (reg_idx - vrc_rc_pkg::RC_REG_U_X) +: 18]));
    end else if (reg_idx >= vrc_rc_pkg::RC_REG_U_LO && reg_idx < vrc_rc_pkg::RC_REG_U_LO + 6'd4) begin
      reg_rdata = 32'($signed(ranges[20 * (reg_idx - vrc_rc_pkg::RC_REG_U_LO) +: 20]));
    end else begin
      unique case (reg_idx)
        vrc_rc_pkg::RC_REG_ID: reg_rdata = {vrc_pkg::ID_MAGIC, vrc_rc_pkg::RC_ID_VERSION, 8'(AccWidth)};
        vrc_rc_pkg::RC_REG_CTRL: reg_rdata = {30'd0, skip_q, round_q};
        vrc_rc_pkg::RC_REG_STATUS, vrc_rc_pkg::RC_REG_WAIT: begin
          reg_rdata = '0;
          reg_rdata[vrc_rc_pkg::RC_STATUS_BUSY] = frame_i;
          reg_rdata[vrc_rc_pkg::RC_STATUS_DONE] = done_q;
          reg_rdata[vrc_rc_pkg::RC_STATUS_PROTO_ERR] = perr_q;
          reg_rdata[vrc_rc_pkg::RC_STATUS_INIT_DONE] = init_done_i;
          reg_rdata[vrc_rc_pkg::RC_STATUS_CACHE_ERR] = cache_err_q;
          reg_rdata[vrc_rc_pkg::RC_STATUS_SDRAM_ERR] = sdram_err_i;
          reg_rdata[vrc_rc_pkg::RC_STATUS_UPLOADING] = up_full_q;
        end
        vrc_rc_pkg::RC_REG_STOP_AT: reg_rdata = {15'd0, stop_at_q};
        vrc_rc_pkg::RC_REG_SIZE: reg_rdata = {1'b0, height_q, 1'b0, width_q};
        vrc_rc_pkg::RC_REG_UPLOAD: reg_rdata = {8'd0, up_addr_q};
        vrc_rc_pkg::RC_REG_SHADE: reg_rdata = {19'd0, shade_q};
        vrc_rc_pkg::RC_REG_REFL_ZERO: reg_rdata = {16'd0, refl_zero_q};
        vrc_rc_pkg::RC_REG_CYCLES: reg_rdata = cnt_cycles_i;
        vrc_rc_pkg::RC_REG_SAMPLES: reg_rdata = cnt_samples_i;
        vrc_rc_pkg::RC_REG_MISSES: reg_rdata = cnt_misses_i;
        vrc_rc_pkg::RC_REG_BURSTS: reg_rdata = cnt_bursts_i;
        vrc_rc_pkg::RC_REG_BEATS: reg_rdata = cnt_beats_i;
        default: reg_rdata = '0;
      endcase
    end
  end
  assign bus_rdata_o = (in_win && !frame_i) ? win_data_q : (reg_page ? reg_rdata : '0);

  // The window.
  assign win_req_o   = !frame_i && ((wr && in_win) || (bus_re_i && in_win && win_q == WinIdle));
  assign win_we_o    = bus_we_i;
  assign win_addr_o  = bus_addr_i[18:2];
  assign win_wdata_o = bus_wdata_i;

  assign occ_we_o   = wr && in_occ && !refuse;
  assign occ_addr_o = bus_addr_i[12:2];
  assign occ_data_o = bus_wdata_i[15:0];
  assign fg_we_o    = wr && in_gop && !refuse;
  assign fg_waddr_o = bus_addr_i[9:2];
  assign fg_wdata_o = bus_wdata_i[7:0];

  assign up_valid_o = up_full_q;
  assign up_addr_o  = up_addr_q;
  assign up_data_o  = up_buf_q;

  logic reg_wr;
  assign reg_wr = wr && in_reg && !refuse;
  assign start_o = reg_wr && reg_idx == vrc_rc_pkg::RC_REG_START;
  assign sdram_err_clr_o = reg_wr && reg_idx == vrc_rc_pkg::RC_REG_STATUS && bus_wdata_i[vrc_rc_pkg::RC_STATUS_SDRAM_ERR];

  // STOP_AT's reset value, ONE + 1 (no ray stops): a constant of its own,
  // as Icarus 11 casts no function call.
  localparam logic [31:0] StopAtReset = vrc_pkg::one(AccWidth) + 32'd1;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      round_q <= 1'b0;
      skip_q <= 1'b0;
      stop_at_q <= StopAtReset[16:0];
      width_q <= 15'd1;
      height_q <= 15'd1;
      dims_q <= {10'd1, 10'd1, 10'd1};
      box_lo_q <= '0;
      box_hi_q <= '0;
      u_q <= '0;
      v_q <= '0;
      d_q <= '0;
      u_lo_q <= '0;
      v_lo_q <= '0;
      k_lo_q <= '0;
      k_hi_q <= '0;
      shade_q <= 13'(16) << vrc_rc_pkg::RC_SHADE_BITS;
      refl_zero_q <= 16'h8000;
      up_addr_q <= '0;
      up_ok_q <= 1'b0;
      up_full_q <= 1'b0;
      up_cnt_q <= '0;
      up_buf_q <= '0;
      done_q <= 1'b0;
      perr_q <= 1'b0;
      cache_err_q <= 1'b0;
      win_q <= WinIdle;
      win_data_q <= '0;
    end else begin
      if (done_set_i) done_q <= 1'b1;
      if (cache_err_i) cache_err_q <= 1'b1;
      if ((wr && refuse) || (rd && in_win && frame_i)) perr_q <= 1'b1;
      // A refused UPLOAD disarms the upload: no word goes anywhere the host
      // did not name.
      if (wr && in_reg && reg_idx == vrc_rc_pkg::RC_REG_UPLOAD && refuse) begin
        up_ok_q <= 1'b0;
        up_cnt_q <= 2'd0;
      end
      // The window read's three clocks.
      unique case (win_q)
        WinIdle: if (bus_re_i && in_win && !frame_i) win_q <= WinWait;
        WinWait: win_q <= WinData;
        default: if (!bus_re_i || bus_ready_o) win_q <= WinIdle;
      endcase
      if (win_q == WinWait) win_data_q <= win_rdata_i;
      // The upload's burst goes to the SDRAM.
      if (up_full_q && up_ready_i) begin
        up_full_q <= 1'b0;
        up_addr_q <= up_next[23:0];
        if (up_next[24]) up_ok_q <= 1'b0;  // past the SDRAM's last word
      end
      if (wr && in_up && !refuse) begin
        up_buf_q[32 * up_cnt_q +: 32] <= bus_wdata_i;
        up_cnt_q <= up_cnt_q + 2'd1;
        if (up_cnt_q == 2'd3) up_full_q <= 1'b1;
      end
      if (reg_wr) begin
        unique case (reg_idx)
          vrc_rc_pkg::RC_REG_CTRL: {skip_q, round_q} <= bus_wdata_i[1:0];
          vrc_rc_pkg::RC_REG_STATUS: begin
            if (bus_wdata_i[vrc_rc_pkg::RC_STATUS_DONE]) done_q <= 1'b0;
            if (bus_wdata_i[vrc_rc_pkg::RC_STATUS_PROTO_ERR]) perr_q <= 1'b0;
            if (bus_wdata_i[vrc_rc_pkg::RC_STATUS_CACHE_ERR]) cache_err_q <= 1'b0;
          end
          vrc_rc_pkg::RC_REG_START: done_q <= 1'b0;
          vrc_rc_pkg::RC_REG_STOP_AT: stop_at_q <= bus_wdata_i[16:0];
          vrc_rc_pkg::RC_REG_SHADE: shade_q <= bus_wdata_i[12:0];
          vrc_rc_pkg::RC_REG_REFL_ZERO: refl_zero_q <= bus_wdata_i[15:0];
          vrc_rc_pkg::RC_REG_SIZE: begin
            width_q <= bus_wdata_i[14:0];
            height_q <= bus_wdata_i[30:16];
          end
          vrc_rc_pkg::RC_REG_UPLOAD: begin
            up_addr_q <= bus_wdata_i[23:0];
            up_ok_q <= 1'b1;
            // Words of a burst not finished are dropped, as an error.
            if (up_cnt_q != 2'd0) perr_q <= 1'b1;
            up_cnt_q <= 2'd0;
          end
          default: begin
            if (reg_idx >= vrc_rc_pkg::RC_REG_DIM_X && reg_idx < vrc_rc_pkg::RC_REG_DIM_X + 6'd3) begin
              dims_q[10 * (reg_idx - vrc_rc_pkg::RC_REG_DIM_X) +: 10] <= bus_wdata_i[9:0];
            end else if (reg_idx >= vrc_rc_pkg::RC_REG_BOX_X && reg_idx < vrc_rc_pkg::RC_REG_BOX_X + 6'd3) begin
              box_lo_q[16 * (reg_idx - vrc_rc_pkg::RC_REG_BOX_X) +: 16] <= bus_wdata_i[15:0];
              box_hi_q[16 * (reg_idx - vrc_rc_pkg::RC_REG_BOX_X) +: 16] <= bus_wdata_i[31:16];
            end else if (reg_idx >= vrc_rc_pkg::RC_REG_U_X && reg_idx < vrc_rc_pkg::RC_REG_U_X + 6'd3) begin
              u_q[18 * (reg_idx - vrc_rc_pkg::RC_REG_U_X) +: 18] <= bus_wdata_i[17:0];
            end else if (reg_idx >= vrc_rc_pkg::RC_REG_U_X + 6'd3 && reg_idx < vrc_rc_pkg::RC_REG_U_X + 6'd6) begin
              v_q[18 * (reg_idx - vrc_rc_pkg::RC_REG_U_X - 6'd3) +: 18] <= bus_wdata_i[17:0];
            end else if (reg_idx >= vrc_rc_pkg::RC_REG_U_X + 6'd6 && reg_idx < vrc_rc_pkg::RC_REG_U_X + 6'd9) begin
              d_q[18 * (reg_idx - vrc_rc_pkg::RC_REG_U_X - 6'd6) +: 18] <= bus_wdata_i[17:0];
            end else if (reg_idx == vrc_rc_pkg::RC_REG_U_LO) begin
              u_lo_q <= bus_wdata_i[19:0];
            end else if (reg_idx == vrc_rc_pkg::RC_REG_U_LO + 6'd1) begin
              v_lo_q <= bus_wdata_i[19:0];
            end else if (reg_idx == vrc_rc_pkg::RC_REG_U_LO + 6'd2) begin
              k_lo_q <= bus_wdata_i[19:0];
            end else if (reg_idx == vrc_rc_pkg::RC_REG_U_LO + 6'd3) begin
              k_hi_q <= bus_wdata_i[19:0];
            end
          end
        endcase
      end
    end
  end

  assign round_o = round_q;
  assign skip_o = skip_q;
  assign stop_at_o = stop_at_q;
  assign width_o = width_q;
  assign height_o = height_q;
  assign dims_o = dims_q;
  assign box_lo_o = box_lo_q;
  assign box_hi_o = box_hi_q;
  assign u_o = u_q;
  assign v_o = v_q;
  assign d_o = d_q;
  assign u_lo_o = u_lo_q;
  assign v_lo_o = v_lo_q;
  assign k_lo_o = k_lo_q;
  assign k_hi_o = k_hi_q;
  assign proto_err_o = perr_q;
  assign refl_en_o = shade_q[vrc_rc_pkg::RC_SHADE_REFL];
  assign gop_en_o = shade_q[vrc_rc_pkg::RC_SHADE_GOP];
  assign mode_o = shade_q[vrc_rc_pkg::RC_SHADE_MODE +: 2];
  assign values_o = shade_q[vrc_rc_pkg::RC_SHADE_VALUES];
  assign bits_o = shade_q[vrc_rc_pkg::RC_SHADE_BITS +: 5];
  assign refl_zero_o = refl_zero_q;

  // Byte lanes: the bus moves whole words.
  logic unused_ok;
  assign unused_ok = ^{bus_addr_i[1:0], shade_q[7:5]};
endmodule : vrc_rc_regs
