// SPDX-License-Identifier: MIT
// One pipeline of the ray-casting core (docs/RAYCAST.md) built from its
// blocks for synthesis on an iCE40 (docs/FPGA.md "The ray-casting
// pipeline"): it is what `make fpga-raycast` synthesises and times, not the
// core itself (rtl/raycast/vrc_rc_top.sv). Nothing reaches the outside but
// the SPI target's four pins and the SDRAM's, so every block is there
// because its results are observable through them. Part = 1 or 2 builds
// one half (the whole fits no iCE40): the back end, with the beats written
// by the host, or the front end, with the beats folded into a signature.
//
//   ray generator -> occupancy map -> voxel cache <-> SDRAM controller
//     -> interpolator -> map table -> compositing (vrc_datapath) -> pixel
//
// - The generator's beats go to stage A, which asks the occupancy map about
//   the beat's cell (the answer the clock after, while A holds the beat). A
//   beat goes on to the cache when it is inside and not skipped (it is
//   composited) or when it ends its ray (then it carries no sample, and asks
//   the cache for cell 0, so every ray ends in order). The others are
//   dropped; a skipped sample still takes its beat's clock.
// - The cache carries {fx, fy, fz, composite, ray end} beside the cell; the
//   interpolator the two flags; the table stage reads the entry of the
//   sample's value (2^TableBits entries; a value beyond them sets the
//   sticky table error and reads entry value mod 2^TableBits).
// - Compositing is the contract's vrc_datapath at AccWidth. The clock after
//   a ray's last beat, its accumulators go to the pixel register (the
//   pipeline waits while that register is full) and are cleared: a bubble a
//   ray. Pixels come out in the generator's order, row by row; the host
//   reads them one at a time (PIX_RG, then PIX_BA, which frees it).
// - The host bus is vrc_fpga_spi's (one transfer a frame). Byte address
//   bits [19:18] select: 0 registers (index [7:2], below), 1 the map table
//   (entry [17:2]), 2 the occupancy map (word [13:2], data [15:0]), 3 the
//   SDRAM write buffer (word [4:2] of 8, data [15:0]); a CTRL write with
//   bit 4 writes the buffer as one burst at SDRAM_WADDR (the host's way of
//   loading the volume in brick order). Table writes wait until the
//   pipeline is idle (it shares the table's one port).
//
//   index  write                           read
//   0      CTRL: b0 start, b1 flush cache,  STATUS: b0 busy, b1 pixel ready,
//          b2 clear counters, b3 clear      b2 table error, b3 cache error,
//          errors, b4 SDRAM burst write     b4 SDRAM init done, b5 SDRAM
//                                           error, b6 SDRAM busy, b7 opaque,
//                                           b8 write pending
//   1      ROUND b0 (0 trunc, 1 nearest)    ROUND (the other registers
//                                           read 0)
//   2..10  Ux Uy Uz Vx Vy Vz Dx Dy Dz (18-bit signed Q16); with Part = 1,
//          2 is BEAT_CELL and 3 BEAT (g_host_beats)
//   11..14 u_lo, v_lo, k_lo, k_hi (20-bit signed)
//   15, 16 W, H
//   17..19 box per axis, hi << 16 | lo
//   20..22 N - 1 per axis
//   23     cache base (word address, a multiple of 8)
//   24     SDRAM_WADDR                      25 PIX_RG: Cr << 16 | Cg
//                                           26 PIX_BA: Cb << 16 | A (frees it)
//                                           27..29 cache hits, misses, bursts
//                                           (Part = 2: 27 the signature)
//                                           30 pixels out this frame
module vrc_rc_fpga_pipe #(
  parameter int AccWidth    = 12,
  parameter int VoxWidth    = 16,   // the interpolated bits of each 16-bit voxel
  parameter int TableBits   = 15,
  parameter int OB          = 4,    // occupancy map: 2^OB blocks an axis
  parameter int ClkPeriodPs = 41667, // SDRAM timings at 24 MHz
  // 0: the whole pipeline. 1: the back end alone (no ray generator; the
  // host writes the beats, BEAT_CELL then BEAT). 2: the front end alone
  // (generator and occupancy map; the beats the cache would take are
  // folded into a signature, read at index 27; no SDRAM traffic).
  parameter int Part        = 0
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        spi_sck_i,
  input  logic        spi_cs_ni,
  input  logic        spi_mosi_i,
  output logic        spi_miso_o,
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
  localparam int CW = 9;  // cache coordinates, volumes up to 512 an axis

  // ---- Host bus and registers -------------------------------------------
  logic        bus_req, bus_we, bus_done_q;
  logic [19:0] bus_addr;
  logic [31:0] bus_wdata, bus_rdata_q;

  vrc_fpga_spi u_spi (
    .clk_i, .rst_ni, .sck_i(spi_sck_i), .cs_ni(spi_cs_ni), .mosi_i(spi_mosi_i),
    .miso_o(spi_miso_o), .req_o(bus_req), .we_o(bus_we), .addr_o(bus_addr),
    .wdata_o(bus_wdata), .done_i(bus_done_q), .rdata_i(bus_rdata_q));

  logic        busy, pix_valid_q, table_err_q, wr_pend_q;
  logic        start_q, flush_q, cnt_clear_q, err_clear_q;
  logic [AccWidth-1:0] pix_a_q, pix_r_q, pix_g_q, pix_b_q;
  logic [31:0] pix_count_q, cnt_hits, cnt_misses, cnt_bursts;
  logic [127:0]     wbuf_q;  // word w at [16 w +: 16]
  logic        cache_err, sd_init_done, sd_err, sd_busy, opaque, pix_free;
  logic [1:0]  region;
  logic [4:0]  reg_idx;
  logic        act, table_wr, occ_wr, round, round_q;
  logic        rg_ready;

  assign region   = bus_addr[19:18];
  assign reg_idx  = bus_addr[6:2];
  // A transfer is acted on once, the clock its request is seen; a table
  // write waits for the idle pipeline.
  assign act      = bus_req && !bus_done_q && !(bus_we && region == 2'd1 && busy) &&
                    !(Part == 1 && bus_we && region == 2'd0 && reg_idx == 5'd3 && !rg_ready);
  assign table_wr = act && bus_we && region == 2'd1;
  assign occ_wr   = act && bus_we && region == 2'd2;
  assign pix_free = act && !bus_we && region == 2'd0 && reg_idx == 5'd26;
  assign round    = round_q;

  // The pixel's channels, B <= 16 bits each, as two read words.
  logic [31:0] pix_rg, pix_ba;
  assign pix_rg = {16'(pix_r_q), 16'(pix_g_q)};
  assign pix_ba = {16'(pix_b_q), 16'(pix_a_q)};

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      bus_done_q  <= 1'b0;
      bus_rdata_q <= '0;
      start_q     <= 1'b0;
      flush_q     <= 1'b0;
      cnt_clear_q <= 1'b0;
      err_clear_q <= 1'b0;
    end else begin
      bus_done_q  <= act;
      start_q     <= act && bus_we && region == 2'd0 && reg_idx == 5'd0 && bus_wdata[0];
      flush_q     <= act && bus_we && region == 2'd0 && reg_idx == 5'd0 && bus_wdata[1];
      cnt_clear_q <= act && bus_we && region == 2'd0 && reg_idx == 5'd0 && bus_wdata[2];
      err_clear_q <= act && bus_we && region == 2'd0 && reg_idx == 5'd0 && bus_wdata[3];
      if (act && !bus_we) begin
        unique case (reg_idx)
          5'd0:  bus_rdata_q <= {23'b0, wr_pend_q, opaque, sd_busy, sd_err, sd_init_done,
                                 cache_err, table_err_q, pix_valid_q, busy};
          5'd25: bus_rdata_q <= pix_rg;
          5'd26: bus_rdata_q <= pix_ba;
          5'd27: bus_rdata_q <= cnt_hits;
          5'd28: bus_rdata_q <= cnt_misses;
          5'd29: bus_rdata_q <= cnt_bursts;
          5'd30: bus_rdata_q <= pix_count_q;
          5'd31: bus_rdata_q <= 32'h5243_0000 | AccWidth;  // "RC", B
          5'd1:  bus_rdata_q <= {31'b0, round};
          default: bus_rdata_q <= '0;
        endcase
      end
    end
  end


  // The frame's registers, each only as wide as its field.
  logic [161:0] basis_q;   // Ux Uy Uz Vx Vy Vz Dx Dy Dz, 18 bits each
  logic [79:0]  range_q;   // u_lo v_lo k_lo k_hi, 20 bits each
  logic [29:0]  size_q;    // W, H
  logic [95:0]  box_q;     // hi << 16 | lo per axis
  logic [47:0]  dim_q;     // N - 1 per axis
  logic [23:0]  base_q, waddr_q;
  logic         wr_reg;
  assign wr_reg = act && bus_we && region == 2'd0;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      basis_q <= '0;
      range_q <= '0;
      size_q  <= '0;
      box_q   <= '0;
      dim_q   <= '0;
      base_q  <= '0;
      waddr_q <= '0;
      wbuf_q  <= '0;
      round_q <= 1'b0;
    end else begin
      if (wr_reg && reg_idx == 5'd1) round_q <= bus_wdata[0];
      for (int r = 0; r < 9; r++) begin
        if (wr_reg && reg_idx == 5'(2 + r)) basis_q[18*r +: 18] <= bus_wdata[17:0];
      end
      for (int r = 0; r < 4; r++) begin
        if (wr_reg && reg_idx == 5'(11 + r)) range_q[20*r +: 20] <= bus_wdata[19:0];
      end
      for (int r = 0; r < 2; r++) begin
        if (wr_reg && reg_idx == 5'(15 + r)) size_q[15*r +: 15] <= bus_wdata[14:0];
      end
      for (int r = 0; r < 3; r++) begin
        if (wr_reg && reg_idx == 5'(17 + r)) box_q[32*r +: 32] <= bus_wdata;
        if (wr_reg && reg_idx == 5'(20 + r)) dim_q[16*r +: 16] <= bus_wdata[15:0];
      end
      if (wr_reg && reg_idx == 5'd23) base_q <= bus_wdata[23:0];
      if (wr_reg && reg_idx == 5'd24) waddr_q <= bus_wdata[23:0];
      for (int w = 0; w < 8; w++) begin
        if (act && bus_we && region == 2'd3 && bus_addr[4:2] == 3'(w)) begin
          wbuf_q[16*w +: 16] <= bus_wdata[15:0];
        end
      end
    end
  end

  // ---- Ray generator ----------------------------------------------------
  logic        rg_busy, rg_valid, rg_inside, rg_end;
  logic [47:0] rg_cell, box_lo, box_hi;
  logic [23:0] rg_frac;
  logic [2:0]  rg_last;
  logic [14:0] rg_i, rg_j;
  logic [19:0] rg_k;
  logic [119:0] rg_pos;
  logic        rg_done, rg_start_beat, rg_frame_end;

  for (genvar a = 0; a < 3; a++) begin : g_axis
    assign box_lo[16*a +: 16] = box_q[32*a +: 16];
    assign box_hi[16*a +: 16] = box_q[32*a + 16 +: 16];
  end

  if (Part != 1) begin : g_raygen
    vrc_rc_raygen u_raygen (
      .clk_i, .rst_ni,
      .u_i(basis_q[0 +: 54]), .v_i(basis_q[54 +: 54]), .d_i(basis_q[108 +: 54]),
      .u_lo_i(range_q[0 +: 20]), .v_lo_i(range_q[20 +: 20]),
      .k_lo_i(range_q[40 +: 20]), .k_hi_i(range_q[60 +: 20]),
      .width_i(size_q[0 +: 15]), .height_i(size_q[15 +: 15]),
      .box_lo_i(box_lo), .box_hi_i(box_hi), .dim_last_i(dim_q),
      .start_i(start_q), .busy_o(rg_busy), .done_o(rg_done),
      .skip_i(1'b0), .skip_k_i('0), .leap_i(1'b0),
      .valid_o(rg_valid), .ready_i(rg_ready),
      .pix_i_o(rg_i), .pix_j_o(rg_j), .k_o(rg_k), .pos_o(rg_pos),
      .inside_o(rg_inside), .cell_o(rg_cell), .frac_o(rg_frac), .last_o(rg_last),
      .ray_start_o(rg_start_beat), .ray_end_o(rg_end), .frame_end_o(rg_frame_end));
  end else begin : g_host_beats
    // BEAT_CELL (index 2): x0, y0, z0 at [8:0], [17:9], [26:18]; a write of
    // BEAT (index 3): fx, fy, fz at [23:0], inside [24], ray end [25] is the
    // beat, taken when stage A is free (the write waits until then).
    logic [3*CW-1:0] hb_cell_q;
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        hb_cell_q <= '0;
      end else if (wr_reg && reg_idx == 5'd2) begin
        hb_cell_q <= bus_wdata[3*CW-1:0];
      end
    end
    assign rg_valid = wr_reg && reg_idx == 5'd3;
    assign rg_busy  = 1'b0;
    assign rg_cell  = {7'b0, hb_cell_q[2*CW +: CW], 7'b0, hb_cell_q[CW +: CW],
                       7'b0, hb_cell_q[0 +: CW]};
    assign rg_frac   = bus_wdata[23:0];
    assign rg_inside = bus_wdata[24];
    assign rg_end    = bus_wdata[25];
    assign {rg_done, rg_i, rg_j, rg_k, rg_pos, rg_last, rg_start_beat, rg_frame_end} = '0;
  end

  // ---- Stage A: the occupancy map's answer ------------------------------
  logic          a_valid_q, a_inside_q, a_end_q, a_comp, a_fwd, a_take, rg_fire;
  logic [3*CW-1:0] a_cell_q, q_cell;
  logic [23:0]   a_frac_q;
  logic          occ_skip, occ_skip_valid, cache_in_ready;

  assign rg_fire  = rg_valid && rg_ready;
  assign a_comp   = a_inside_q && !occ_skip;
  assign a_fwd    = a_comp || a_end_q;
  assign a_take   = a_valid_q && (!a_fwd || cache_in_ready);
  assign rg_ready = !a_valid_q || a_take;
  // The map reads the cell of the beat A takes this clock, else A's own, so
  // its answer is always A's beat's.
  assign q_cell   = rg_fire ? {rg_cell[32 +: CW], rg_cell[16 +: CW], rg_cell[0 +: CW]}
                            : a_cell_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      a_valid_q  <= 1'b0;
      a_inside_q <= 1'b0;
      a_end_q    <= 1'b0;
      a_cell_q   <= '0;
      a_frac_q   <= '0;
    end else if (rg_ready) begin
      a_valid_q  <= rg_valid;
      a_inside_q <= rg_inside;
      a_end_q    <= rg_end;
      a_cell_q   <= q_cell;
      a_frac_q   <= rg_frac;
    end
  end

  vrc_rc_cache_occ #(.CoordWidth(CW), .OB(OB)) u_occ (
    .clk_i, .rst_ni, .wr_valid_i(occ_wr), .wr_addr_i(bus_addr[3*OB-3:2]),
    .wr_data_i(bus_wdata[15:0]), .q_valid_i(1'b1),
    .q_x0_i(q_cell[0 +: CW]), .q_y0_i(q_cell[CW +: CW]), .q_z0_i(q_cell[2*CW +: CW]),
    .skip_valid_o(occ_skip_valid), .skip_o(occ_skip));

  logic back_busy;
  if (Part != 2) begin : g_back
    // ---- Voxel cache and SDRAM --------------------------------------------
    logic          c_valid, c_ready, c_comp, c_end;
    logic [127:0]  c_vox;
    logic [23:0]   c_frac;
    logic          cq_valid, cq_ready, cq_write;
    logic [23:0]   cq_addr;
    logic [127:0]  cq_wdata, rd_data, wbuf;
    logic [3:0]    cq_tag, rd_tag;
    logic          rd_valid, sd_req_valid, sd_req_ready, host_sel;
    logic [3*CW-1:0] c_cell;

    assign c_cell = a_comp ? a_cell_q : '0;

    vrc_rc_cache #(.CoordWidth(CW), .PayloadWidth(26)) u_cache (
      .clk_i, .rst_ni,
      .cfg_nx_i(dim_q[0 +: CW+1] + 1'b1), .cfg_ny_i(dim_q[16 +: CW+1] + 1'b1),
      .cfg_nz_i(dim_q[32 +: CW+1] + 1'b1), .cfg_base_i(base_q),
      .flush_i(flush_q),
      .in_valid_i(a_valid_q && a_fwd), .in_ready_o(cache_in_ready),
      .in_x0_i(c_cell[0 +: CW]), .in_y0_i(c_cell[CW +: CW]), .in_z0_i(c_cell[2*CW +: CW]),
      .in_payload_i({a_frac_q, a_comp, a_end_q}),
      .out_valid_o(c_valid), .out_ready_i(c_ready), .out_vox_o(c_vox),
      .out_payload_o({c_frac, c_comp, c_end}),
      .req_valid_o(cq_valid), .req_ready_i(cq_ready), .req_write_o(cq_write),
      .req_addr_o(cq_addr), .req_wdata_o(cq_wdata), .req_tag_o(cq_tag),
      .rd_valid_i(rd_valid), .rd_data_i(rd_data), .rd_tag_i(rd_tag),
      .cnt_clear_i(cnt_clear_q), .cnt_hits_o(cnt_hits), .cnt_misses_o(cnt_misses),
      .cnt_bursts_o(cnt_bursts), .err_o(cache_err));

    // The host's burst writes go in when the cache asks for nothing.
    assign wbuf         = wbuf_q;
    assign host_sel     = wr_pend_q && !cq_valid;
    assign sd_req_valid = cq_valid || wr_pend_q;
    assign cq_ready     = sd_req_ready && !host_sel;

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        wr_pend_q <= 1'b0;
      end else if (act && bus_we && region == 2'd0 && reg_idx == 5'd0 && bus_wdata[4]) begin
        wr_pend_q <= 1'b1;
      end else if (host_sel && sd_req_ready) begin
        wr_pend_q <= 1'b0;
      end
    end

    vrc_rc_sdram #(.ClkPeriodPs(ClkPeriodPs)) u_sdram (
      .clk_i, .rst_ni,
      .req_valid_i(sd_req_valid), .req_ready_o(sd_req_ready),
      .req_write_i(host_sel ? 1'b1 : cq_write),
      .req_addr_i(host_sel ? waddr_q : cq_addr),
      .req_wdata_i(host_sel ? wbuf : cq_wdata),
      .req_tag_i(cq_tag),
      .rd_valid_o(rd_valid), .rd_data_o(rd_data), .rd_tag_o(rd_tag),
      .init_done_o(sd_init_done), .busy_o(sd_busy), .proto_err_o(sd_err),
      .proto_err_clr_i(err_clear_q),
      .sdram_cke_o, .sdram_cs_no, .sdram_ras_no, .sdram_cas_no, .sdram_we_no,
      .sdram_ba_o, .sdram_a_o, .sdram_dqm_o, .sdram_dq_o, .sdram_dq_oe_o, .sdram_dq_i);

    // ---- Interpolator -----------------------------------------------------
    logic [8*VoxWidth-1:0] i_vox;
    logic                  i_valid, i_ready, i_comp, i_end;
    logic [VoxWidth-1:0]   i_value;

    for (genvar n = 0; n < 8; n++) begin : g_corner
      assign i_vox[VoxWidth*n +: VoxWidth] = c_vox[16*n +: VoxWidth];
      if (VoxWidth < 16) begin : g_high
        logic unused_high;  // bits above the data's r
        assign unused_high = ^c_vox[16*n + VoxWidth +: 16 - VoxWidth];
      end
    end

    vrc_rc_interp #(.VoxWidth(VoxWidth), .Signed(0), .TagWidth(2)) u_interp (
      .clk_i, .rst_ni, .valid_i(c_valid), .ready_o(c_ready), .vox_i(i_vox),
      .fx_i(c_frac[7:0]), .fy_i(c_frac[15:8]), .fz_i(c_frac[23:16]),
      .tag_i({c_comp, c_end}), .valid_o(i_valid), .ready_i(i_ready),
      .value_o(i_value), .tag_o({i_comp, i_end}));

    // ---- Map table and compositing ----------------------------------------
    logic          t_valid_q, t_comp_q, t_end_q, t_fire, clr_pend_q, i_fire;
    logic [31:0]   entry;
    logic [AccWidth-1:0] acc_a, acc_r, acc_g, acc_b;
    logic          sat;
    logic [7:0]    inflight_q;

    assign i_fire  = i_valid && i_ready;
    assign t_fire  = t_valid_q && !clr_pend_q;
    assign i_ready = !t_valid_q || t_fire;

    // The value as a table index: its low TableBits bits (8-bit voxels: zero-extended).
    logic [TableBits-1:0] t_index;
    if (VoxWidth >= TableBits) begin : g_index_low
      assign t_index = i_value[TableBits-1:0];
    end else begin : g_index_ext
      assign t_index = {{(TableBits - VoxWidth){1'b0}}, i_value};
    end
    vrc_rc_fpga_table #(.TableBits(TableBits)) u_table (
      .clk_i, .we_i(table_wr), .re_i(i_fire),
      .addr_i(table_wr ? bus_addr[TableBits+1:2] : t_index),
      .wdata_i(bus_wdata), .rdata_o(entry));

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        t_valid_q   <= 1'b0;
        t_comp_q    <= 1'b0;
        t_end_q     <= 1'b0;
        clr_pend_q  <= 1'b0;
        pix_valid_q <= 1'b0;
        table_err_q <= 1'b0;
        pix_count_q <= '0;
        pix_a_q     <= '0;
        pix_r_q     <= '0;
        pix_g_q     <= '0;
        pix_b_q     <= '0;
        inflight_q  <= '0;
      end else begin
        if (i_ready) begin
          t_valid_q <= i_valid;
          t_comp_q  <= i_comp;
          t_end_q   <= i_end;
        end
        if (i_fire && i_comp && VoxWidth > TableBits && (i_value >> TableBits) != '0) begin
          table_err_q <= 1'b1;
        end else if (err_clear_q) begin
          table_err_q <= 1'b0;
        end
        if (t_fire && t_end_q) begin
          clr_pend_q <= 1'b1;
        end else if (clr_pend_q && !pix_valid_q) begin
          clr_pend_q <= 1'b0;
        end
        if (clr_pend_q && !pix_valid_q) begin
          pix_valid_q <= 1'b1;
          pix_a_q     <= acc_a;
          pix_r_q     <= acc_r;
          pix_g_q     <= acc_g;
          pix_b_q     <= acc_b;
          pix_count_q <= pix_count_q + 32'd1;
        end else if (pix_free) begin
          pix_valid_q <= 1'b0;
        end else if (start_q) begin
          pix_count_q <= '0;
        end
        // Beats between the cache's input and the compositing.
        inflight_q <= inflight_q + 8'(a_valid_q && a_fwd && cache_in_ready) - 8'(t_fire);
      end
    end

    vrc_datapath #(.AccWidth(AccWidth)) u_datapath (
      .clk_i, .rst_ni, .clear_i(start_q || (clr_pend_q && !pix_valid_q)),
      .en_i(t_fire && t_comp_q), .entry_i(entry), .round_i(round),
      .acc_a_o(acc_a), .acc_r_o(acc_r), .acc_g_o(acc_g), .acc_b_o(acc_b),
      .sat_o(sat), .opaque_o(opaque));
    assign back_busy = inflight_q != '0 || t_valid_q || clr_pend_q;
    logic unused_back;
    assign unused_back = ^{sat, i_value};
  end else begin : g_signature
    // The beats the cache would take, folded into a signature.
    logic [31:0] sig_q;
    logic [52:0] beat;
    assign beat = {a_cell_q, a_frac_q, a_comp, a_end_q};
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        sig_q <= '0;
      end else if (start_q) begin
        sig_q <= '0;
      end else if (a_valid_q && a_fwd) begin
        sig_q <= {sig_q[30:0], sig_q[31]} ^ beat[31:0] ^ {11'b0, beat[52:32]};
      end
    end
    assign cache_in_ready = 1'b1;
    assign cnt_hits       = sig_q;
    assign {cnt_misses, cnt_bursts, cache_err, sd_init_done, sd_busy, sd_err, opaque} = '0;
    assign {pix_valid_q, table_err_q, wr_pend_q, pix_count_q} = '0;
    assign {pix_a_q, pix_r_q, pix_g_q, pix_b_q} = '0;
    assign {sdram_cke_o, sdram_cs_no, sdram_ras_no, sdram_cas_no, sdram_we_no} = 5'b01111;
    assign {sdram_ba_o, sdram_a_o, sdram_dqm_o, sdram_dq_o, sdram_dq_oe_o} = '0;
    assign back_busy = 1'b0;
    logic unused_sig;
    assign unused_sig = ^{sdram_dq_i, table_wr, occ_wr, cnt_clear_q, err_clear_q, flush_q,
                          pix_free, round, base_q, waddr_q, wbuf_q, bus_addr[17:5], dim_q[47:32+CW+1],
                          dim_q[31:16+CW+1], dim_q[15:CW+1]};
  end

  assign busy = rg_busy || a_valid_q || back_busy;

  logic unused_ok;
  assign unused_ok = ^{rg_done, rg_start_beat, rg_frame_end, rg_last, rg_i, rg_j, rg_k,
                       rg_pos, occ_skip_valid, rg_cell[47:32+CW], rg_cell[31:16+CW],
                       rg_cell[15:CW], basis_q, range_q, size_q, box_q, dim_q, box_lo, box_hi,
                       bus_addr[17:TableBits+2], bus_addr[1:0]};
endmodule
