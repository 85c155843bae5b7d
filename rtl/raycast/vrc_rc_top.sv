// SPDX-License-Identifier: MIT
// The ray-casting core (issue 29, docs/RAYCAST.md "The core wired"): it
// renders a view by itself, the volume in board SDRAM, the table and the
// image in the board SRAM. Per frame, one beat a clock:
//
//   ray generator (vrc_rc_raygen)       pixels in strips of two columns
//                                       (RayStrips), samples k_lo .. k_hi
//   F: occupancy map (vrc_rc_cache_occ) drops beats outside the box, samples
//                                       the map skips (CTRL.skip), samples of
//                                       a ray that has stopped
//   P: one sample held                  so that a ray's last sample carries
//                                       the ray's end
//   cells (vrc_rc_cells)                the sample's cell, or with the gradient on
//                                       (SHADE) its 7 cells, one a clock
//   voxel cache (vrc_rc_cache_nb)       the cell's 8 corners from SDRAM bricks;
//                                       look-ups go on while misses are read
//   sample (vrc_rc_sample)              the contract's trilinear value; with the
//                                       gradient its direction and magnitude
//                                       indices (vrc_rc_cdiff, vrc_rc_gradient)
//   MIP / MinIP                         the ray's extreme m; only its last sample
//                                       goes on, at m
//   T1, T2: the table in SRAM           {a, R} bank A, {G, B} bank B, a word an
//                                       entry; T2 the reflectance entry (SRAM
//                                       word RC_REFL_WORD + dir / 2), Fg on chip
//   T3: vrc_rc_shade                    the shaded entry (the improved core's
//                                       blocks; the identity unshaded)
//   datapath (vrc_datapath)             the contract's compositing at width B,
//                                       a sample taken only while A < STOP_AT
//   pixel writer                        each ray's accumulators into SRAM word
//                                       0x10000 + 2p ({R, G}, then {B, A}); a
//                                       ray with no sample written as zeros;
//                                       with MIP's values, m after the image
//
// Early termination (DATAPATH "Exact skipping", StopRule): once A >= STOP_AT
// the datapath takes no more of the ray's samples, the ones in flight are
// dropped, and the generator skips the rest of the ray. Empty-space skipping
// drops the samples whose cell's block the host's map marks (exactly
// ViewSkip::Skip), so the accumulators are brute force's. The host reads the
// image through the window once STATUS.DONE is set. vrc_rc_regs has the bus.
module vrc_rc_top #(
  parameter int AccWidth    = 12,
  parameter int ClkPeriodPs = 7500,
  parameter int InitPs      = 100000000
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
  input  logic [15:0] sdram_dq_i,
  // Test ports (docs/RAYCAST.md "Faults, probes and traces"): a board
  // without a tester ties fault_reg_i to 0 (vrc_rc_fault: no fault). The
  // probes show the sample the datapath takes at the next edge (its pixel
  // and table entry) and the accumulators.
  input  logic [3:0]            fault_reg_i,
  input  logic [1:0]            fault_kind_i,
  input  logic [7:0]            fault_bit_i,
  output logic                  probe_take_o,
  output logic [15:0]           probe_pix_o,
  output logic [31:0]           probe_entry_o,
  output logic [4*AccWidth-1:0] probe_acc_o
);
  localparam int CW = 9;    // voxel coordinates (the cache's)
  localparam int PXW = 16;  // pixel index
  localparam logic [16:0] ImageWord = 17'(vrc_rc_pkg::RC_IMAGE_WORD);
  // The rays' order: strips of 2^StripLog2 columns, each top to bottom (the
  // cache reads each brick fewer times than row by row); the pixel writer
  // writes each ray at its own pixel (vrc_rc_pixorder).
  localparam bit RayStrips = 1'b1;
  localparam int StripLog2 = 1;

  // --- registers --------------------------------------------------------
  logic        round, skip_en, start, frame_q, done_set;
  logic [16:0] stop_at, stop_at_r;
  logic [161:0] basis_r;
  logic [79:0]  range_r;
  logic [14:0] width, height;
  logic [29:0] dims;
  logic [47:0] box_lo, box_hi;
  logic [53:0] u, v, d;
  logic [19:0] u_lo, v_lo, k_lo, k_hi;
  logic [31:0] cnt_cycles_q, cnt_samples_q, cnt_beats_q, cnt_misses, cnt_bursts, cnt_hits;
  logic        cache_err, sdram_perr, sdram_perr_clr, init_done, unused_perr;
  logic        up_valid, up_ready;
  logic [23:0] up_addr;
  logic [127:0] up_data;
  logic        occ_we;
  logic [10:0] occ_addr;
  logic [15:0] occ_data;
  logic        win_req, win_we;
  logic [16:0] win_addr;
  logic [31:0] win_wdata;
  logic        refl_en, gop_en, values_en, fg_we;
  logic [1:0]  mode;
  logic [4:0]  data_bits;
  logic [15:0] refl_zero;
  logic [7:0]  fg_waddr, fg_wdata;

  vrc_rc_regs #(.AccWidth(AccWidth)) u_regs (
    .clk_i, .rst_ni, .bus_addr_i, .bus_wdata_i, .bus_we_i, .bus_re_i, .bus_rdata_o, .bus_ready_o,
    .round_o(round), .skip_o(skip_en), .stop_at_o(stop_at_r), .width_o(width), .height_o(height),
    .dims_o(dims), .box_lo_o(box_lo), .box_hi_o(box_hi), .u_o(basis_r[0 +: 54]),
    .v_o(basis_r[54 +: 54]), .d_o(basis_r[108 +: 54]), .u_lo_o(range_r[0 +: 20]),
    .v_lo_o(range_r[20 +: 20]), .k_lo_o(range_r[40 +: 20]), .k_hi_o(range_r[60 +: 20]),
    .refl_en_o(refl_en), .gop_en_o(gop_en), .mode_o(mode), .values_o(values_en),
    .bits_o(data_bits), .refl_zero_o(refl_zero), .fg_we_o(fg_we), .fg_waddr_o(fg_waddr),
    .fg_wdata_o(fg_wdata),
    .start_o(start), .frame_i(frame_q),
    .cnt_cycles_i(cnt_cycles_q), .cnt_samples_i(cnt_samples_q), .cnt_misses_i(cnt_misses),
    .cnt_bursts_i(cnt_bursts), .cnt_beats_i(cnt_beats_q), .done_set_i(done_set),
    .cache_err_i(cache_err), .sdram_err_i(sdram_perr), .sdram_err_clr_o(sdram_perr_clr),
    .init_done_i(init_done), .up_valid_o(up_valid), .up_ready_i(up_ready), .up_addr_o(up_addr),
    .up_data_o(up_data), .occ_we_o(occ_we), .occ_addr_o(occ_addr), .occ_data_o(occ_data),
    .win_req_o(win_req), .win_we_o(win_we), .win_addr_o(win_addr), .win_wdata_o(win_wdata),
    .win_rdata_i({sram_a_dq_i, sram_b_dq_i}), .proto_err_o(unused_perr));

  // --- ray generator ------------------------------------------------------
  logic        rg_busy, rg_done, rg_valid, rg_ready, rg_skip, rg_inside, rg_end, rg_fire;
  logic [47:0] rg_cell, dim_last;
  logic [23:0] rg_frac;
  logic [2:0]  unused_rg_last;
  logic [14:0] unused_rg_i, unused_rg_j;
  logic [19:0] rg_k, rg_skip_k;
  logic [119:0] rg_pos;
  logic        unused_rg_first, unused_rg_fend;
  logic        rg_start_q, rg_seen_done_q;
  for (genvar a = 0; a < 3; a++) begin : g_dim
    assign dim_last[16*a +: 16] = 16'(dims[10*a +: 10]) - 16'd1;
  end

  vrc_rc_raygen #(.Strips(RayStrips), .StripLog2(StripLog2)) u_raygen (
    .clk_i, .rst_ni, .u_i(u), .v_i(v), .d_i(d), .u_lo_i(u_lo), .v_lo_i(v_lo), .k_lo_i(k_lo),
    .k_hi_i(k_hi), .width_i(width), .height_i(height), .box_lo_i(box_lo), .box_hi_i(box_hi),
    .dim_last_i(dim_last), .start_i(rg_start_q), .busy_o(rg_busy), .done_o(rg_done),
    .skip_i(rg_skip), .skip_k_i(rg_skip_k), .leap_i(rg_leap), .valid_o(rg_valid), .ready_i(rg_ready),
    .pix_i_o(unused_rg_i), .pix_j_o(unused_rg_j), .k_o(rg_k), .pos_o(rg_pos),
    .inside_o(rg_inside), .cell_o(rg_cell), .frac_o(rg_frac), .last_o(unused_rg_last),
    .ray_start_o(unused_rg_first), .ray_end_o(rg_end), .frame_end_o(unused_rg_fend));

  // The pixel of the generator's beat: rays ended so far.
  logic [PXW-1:0] rg_pix_q;
  // Early termination, seen from the datapath: A >= STOP_AT on ray stop_pix.
  // MIP's stop: ray mstop_pix_q has m = 2^r - 1 (MinIP: 0).
  logic           stop_hit, mstop_q;
  logic [PXW-1:0] mstop_pix_q;
  logic [PXW-1:0] comp_pix_q;

  // --- F: the beat and its block's bit -----------------------------------
  logic           f_valid_q, f_inside_q, f_end_q, f_take, f_sample, occ_skip, occ_skip_r;
  logic [PXW-1:0] f_pix_q;
  logic [26:0]    f_cell_q;
  logic [23:0]    f_frac_q;
  logic [26:0]    rg_cell9;
  assign rg_cell9 = {rg_cell[32 +: CW], rg_cell[16 +: CW], rg_cell[0 +: CW]};
  assign rg_fire  = rg_valid && rg_ready;
  assign rg_ready = !f_valid_q || f_take;
  // A beat outside the box is no sample; from it the generator leaps.
  // After the ray's last inside sample the rest is outside (a line crosses
  // a box once): to its end. Before its first, on each axis the Q16
  // distance e outside the box: a step moves P by |D_axis| <= 65536, so the
  // next ceil(e / 65536) - 1 samples are outside too, and the ray goes on
  // at k + max over the axes of ceil(e / 65536). Early termination also
  // ends the ray. Each leap costs one bubble, so a leap of 1 is a step.
  logic        rg_seen_in_q, stop_skip, leap_far;
  logic [24:0] leap;
  logic [74:0] leap_axis;  // 25 bits an axis, x low
  for (genvar a = 0; a < 3; a++) begin : g_leap
    logic signed [40:0] p, lo_q16, hi_q16, e;
    assign p      = 41'($signed(rg_pos[40*a +: 40]));
    assign lo_q16 = {9'd0, box_lo[16*a +: 16], 16'd0};
    assign hi_q16 = {9'd0, box_hi[16*a +: 16], 16'd0};
    assign e      = p < lo_q16 ? lo_q16 - p : (p > hi_q16 ? p - hi_q16 : 41'sd0);
    // ceil(e / 65536), saturated (a ray that far away leaps to its end).
    assign leap_axis[25*a +: 25] = e[40:40] != 1'b0 || e[39:16] >= 24'hffffff ? 25'h0ffffff
                          : 25'(e[39:16]) + 25'(e[15:0] != 16'd0);
  end
  always_comb begin
    leap = leap_axis[0 +: 25];
    if (leap_axis[25 +: 25] > leap) leap = leap_axis[25 +: 25];
    if (leap_axis[50 +: 25] > leap) leap = leap_axis[50 +: 25];
  end
  logic signed [24:0] room;
  assign room      = 25'($signed(k_hi)) - 25'($signed(rg_k));
  assign leap_far  = $signed(leap) > room;
  assign stop_skip = (stop_hit && comp_pix_q == rg_pix_q) || (mstop_q && mstop_pix_q == rg_pix_q);
  assign rg_skip   = !rg_end && (stop_skip || (!rg_inside && (rg_seen_in_q || leap >= 25'd2)));
  assign rg_skip_k = (stop_skip || rg_seen_in_q || leap_far) ? k_hi + 20'd1
                                                              : rg_k + leap[19:0];

  // Leaping over an empty block (docs/RAYCAST.md "Leaping over empty
  // blocks"): F's beat is a sample the map skips and not its ray's last, so
  // the generator's beat is the same ray's next. When that beat lies in F's
  // block, every sample of the ray still in the block is skipped as well:
  // the generator leaps past them in the same clock (vrc_rc_raygen leap_i,
  // at most 16 samples on; a beat still in the block leaps again).
  logic       rg_leap;
  logic [2:0] rg_in_fblk;
  for (genvar a = 0; a < 3; a++) begin : g_fblk
    assign rg_in_fblk[a] = rg_pos[40*a + 25 +: 15] == 15'd0 &&
                           rg_pos[40*a + 19 +: 6] == f_cell_q[CW*a + 3 +: 6];
  end
  assign rg_leap = f_valid_q && f_inside_q && skip_en && occ_skip && !f_end_q && (&rg_in_fblk) &&
                   !rg_end;

  logic [26:0] occ_q_cell;
  logic        unused_occ_valid;
  assign occ_q_cell = rg_fire ? rg_cell9 : f_cell_q;
  vrc_rc_cache_occ #(.CoordWidth(CW), .OB(5)) u_occ (
    .clk_i, .rst_ni, .wr_valid_i(occ_we), .wr_addr_i(occ_addr), .wr_data_i(occ_data),
    .q_valid_i(rg_fire), .q_x0_i(occ_q_cell[0 +: CW]), .q_y0_i(occ_q_cell[CW +: CW]),
    .q_z0_i(occ_q_cell[2*CW +: CW]), .skip_valid_o(unused_occ_valid), .skip_o(occ_skip_r));

  assign f_sample = f_valid_q && f_inside_q && !(skip_en && occ_skip) &&
                    !(stop_hit && comp_pix_q == f_pix_q) && !(mstop_q && mstop_pix_q == f_pix_q);

  // --- P: the sample held until the next shows whether it ends its ray ----
  logic           p_valid_q, p_end_q, c_valid, c_ready, c_end, p_fire;
  logic [PXW-1:0] p_pix_q;
  logic [26:0]    p_cell_q;
  logic [23:0]    p_frac_q;
  assign c_valid = p_valid_q && (p_end_q || (f_valid_q && (f_sample || f_end_q)));
  assign c_end   = p_end_q || (f_valid_q && !f_sample && f_end_q);
  assign p_fire  = c_valid && c_ready;
  assign f_take  = f_valid_q && (!c_valid || c_ready);

  // --- the voxel cache and the interpolator -------------------------------
  localparam int PayW = 24 + 1 + PXW;
  logic            sd_req_valid, sd_req_ready, sd_req_write, sd_rd_valid;
  logic            ca_req_valid, ca_req_write;
  logic [23:0]     sd_req_addr, ca_req_addr;
  logic [127:0]    sd_req_wdata, ca_req_wdata, sd_rd_data, ca_vox, ca_vox_r;
  logic [3:0]      sd_req_tag, ca_req_tag, sd_rd_tag;
  logic            ca_out_valid, ca_out_ready;
  logic [PayW-1:0] ca_payload;
  logic            flush_q, unused_sdram_busy;

  // The cells of a sample (vrc_rc_cells): its own, or the gradient's seven.
  logic                 grad_en, cl_valid, cl_ready;
  logic [3*CW-1:0]      cl_cell, cl_dim_last;
  logic [PayW+5:0]      cl_payload, ca_payload_g;
  assign cl_dim_last = {dim_last[32 +: CW], dim_last[16 +: CW], dim_last[0 +: CW]};
  vrc_rc_cells #(.CoordWidth(CW), .PayloadWidth(PayW)) u_cells (
    .grad_i(grad_en), .dim_last_i(cl_dim_last), .in_valid_i(c_valid), .in_ready_o(c_ready),
    .in_cell_i(p_cell_q), .in_payload_i({p_frac_q, c_end, p_pix_q}), .out_valid_o(cl_valid),
    .out_ready_i(cl_ready), .out_cell_o(cl_cell), .out_payload_o(cl_payload), .clk_i, .rst_ni);
  assign ca_payload = ca_payload_g[6 +: PayW];

  vrc_rc_cache_nb #(.CoordWidth(CW), .PayloadWidth(PayW + 6)) u_cache (
    .clk_i, .rst_ni, .cfg_nx_i(dims[0 +: 10]), .cfg_ny_i(dims[10 +: 10]),
    .cfg_nz_i(dims[20 +: 10]), .cfg_base_i(24'd0), .flush_i(flush_q),
    .in_valid_i(cl_valid), .in_ready_o(cl_ready), .in_x0_i(cl_cell[0 +: CW]),
    .in_y0_i(cl_cell[CW +: CW]), .in_z0_i(cl_cell[2*CW +: CW]),
    .in_payload_i(cl_payload), .out_valid_o(ca_out_valid),
    .out_ready_i(ca_out_ready), .out_vox_o(ca_vox_r), .out_payload_o(ca_payload_g),
    .req_valid_o(ca_req_valid), .req_ready_i(frame_q && sd_req_ready),
    .req_write_o(ca_req_write), .req_addr_o(ca_req_addr), .req_wdata_o(ca_req_wdata),
    .req_tag_o(ca_req_tag), .rd_valid_i(sd_rd_valid), .rd_data_i(sd_rd_data),
    .rd_tag_i(sd_rd_tag), .cnt_clear_i(start), .cnt_hits_o(cnt_hits),
    .cnt_misses_o(cnt_misses), .cnt_bursts_o(cnt_bursts), .err_o(cache_err));

  // The SDRAM's one client port: the cache during a frame, else the upload.
  assign sd_req_valid = frame_q ? ca_req_valid : up_valid;
  assign sd_req_write = frame_q ? ca_req_write : 1'b1;
  assign sd_req_addr  = frame_q ? ca_req_addr : up_addr;
  assign sd_req_wdata = frame_q ? ca_req_wdata : up_data;
  assign sd_req_tag   = frame_q ? ca_req_tag : 4'd0;
  assign up_ready     = !frame_q && sd_req_ready;

  vrc_rc_sdram #(.ClkPeriodPs(ClkPeriodPs), .InitPs(InitPs)) u_sdram (
    .clk_i, .rst_ni, .req_valid_i(sd_req_valid), .req_ready_o(sd_req_ready),
    .req_write_i(sd_req_write), .req_addr_i(sd_req_addr), .req_wdata_i(sd_req_wdata),
    .req_tag_i(sd_req_tag), .rd_valid_o(sd_rd_valid), .rd_data_o(sd_rd_data),
    .rd_tag_o(sd_rd_tag), .init_done_o(init_done), .busy_o(unused_sdram_busy),
    .proto_err_o(sdram_perr), .proto_err_clr_i(sdram_perr_clr),
    .sdram_cke_o, .sdram_cs_no, .sdram_ras_no, .sdram_cas_no, .sdram_we_no, .sdram_ba_o,
    .sdram_a_o, .sdram_dqm_o, .sdram_dq_o, .sdram_dq_oe_o, .sdram_dq_i);

  // The value, and with the gradient its direction and magnitude indices.
  logic            i_valid, i_ready;
  logic [15:0]     i_value;
  logic [14:0]     i_dir;
  logic [7:0]      i_mag;
  logic [PXW:0]    i_tag;
  vrc_rc_sample #(.TagWidth(PXW + 1)) u_sample (
    .clk_i, .rst_ni, .grad_i(grad_en), .bits_i(data_bits), .in_valid_i(ca_out_valid),
    .in_ready_o(ca_out_ready), .in_vox_i(ca_vox), .in_idx_i(ca_payload_g[2:0]),
    .in_last_i(ca_payload_g[5:3]), .in_frac_i(ca_payload[PXW + 1 +: 24]),
    .in_tag_i(ca_payload[PXW:0]), .out_valid_o(i_valid), .out_ready_i(i_ready),
    .value_o(i_value), .dir_o(i_dir), .mag_o(i_mag), .tag_o(i_tag));

  // --- the modes and shading, held for a frame ----------------------------
  logic mip_on, minip_on, refl_on, gop_on, vals_on;
  assign mip_on   = mode != 2'd0;
  assign minip_on = mode == 2'd2;
  assign refl_on  = refl_en && !mip_on;
  assign gop_on   = gop_en && !mip_on;
  assign vals_on  = values_en && mip_on;
  assign grad_en  = refl_on || gop_on;

  // --- the table: T1 (address out), T2 (entry in; the reflectance address
  // out), T3 (the reflectance entry in, Fg read: the entry shaded) --------
  logic           t_fire, t_look, bubble_q, pix_idle, wr_want, refl_busy;
  logic           t1_valid_q, t1_end_q, t2_valid_q, t2_end_q, t3_valid_q, t3_end_q, cap_q;
  logic [PXW-1:0] t1_pix_q, t2_pix_q, t3_pix_q;
  logic [15:0]    t1_val_q, t2_val_q, t3_val_q, comp_m_q;
  logic [14:0]    t1_dir_q;
  logic [7:0]     t1_mag_q, t2_mag_q;
  logic           t2_dir_odd_q, t2_dir_zero_q;
  logic [31:0]    entry_q, t3_entry_q, shaded_entry;
  logic [15:0]    refl_q;
  logic           pb_valid_q;
  logic [PXW-1:0] pb_pix_q;
  logic [63:0]    pb_data_q;
  logic [15:0]    pb_m_q;
  assign pix_idle  = !pb_valid_q && !(t1_valid_q && t1_end_q) && !(t2_valid_q && t2_end_q) &&
                     !(t3_valid_q && t3_end_q) && !cap_q;
  // The clock after a shaded sample's table read is its reflectance read.
  assign refl_busy = t1_valid_q && refl_on;
  assign i_ready   = frame_q && !wr_want && !bubble_q && !refl_busy &&
                     (!i_tag[PXW] || pix_idle);
  assign t_fire    = i_valid && i_ready;

  // --- MIP / MinIP: the ray's extreme m so far; only a ray's last sample
  // looks the table up, at m (DATAPATH "MIP and MinIP": the accumulators
  // are one sample of m's entry on a cleared ray) ---------------------------
  logic        have_q;
  logic [15:0] m_q, m_next, t_value;
  always_comb begin
    m_next = i_value;
    if (have_q) begin
      if (minip_on ? m_q < i_value : m_q > i_value) m_next = m_q;
    end
  end
  assign t_value = mip_on ? m_next : i_value;
  // MIP's early stop (DATAPATH "MIP and MinIP": an engine may stop once
  // m = 2^r - 1, MinIP at 0): no later sample can change m, so the ray's
  // samples after it are dropped at F and the generator goes to its end, as
  // for early termination; those already past F leave m as it is.
  logic [15:0] m_extreme;
  logic        m_stop;
  assign m_extreme = minip_on ? 16'd0 : 16'((17'd1 << data_bits) - 17'd1);
  assign m_stop    = mip_on && t_fire && !i_tag[PXW] && m_next == m_extreme;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      mstop_q <= 1'b0;
      mstop_pix_q <= '0;
    end else if (start) begin
      mstop_q <= 1'b0;
    end else if (m_stop) begin
      mstop_q <= 1'b1;
      mstop_pix_q <= i_tag[PXW-1:0];
    end
  end
  assign t_look  = t_fire && (!mip_on || i_tag[PXW]);
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      have_q <= 1'b0;
      m_q <= '0;
    end else if (start) begin
      have_q <= 1'b0;
    end else if (t_fire) begin
      have_q <= !i_tag[PXW];
      m_q <= m_next;
    end
  end

  // --- the shading stage (the improved core's blocks) -----------------------
  vrc_rc_shade u_shade (
    .clk_i, .refl_en_i(refl_on), .gop_en_i(gop_on), .round_i(round), .fg_we_i(fg_we),
    .fg_waddr_i(fg_waddr), .fg_wdata_i(fg_wdata), .fg_re_i(t2_valid_q), .fg_raddr_i(t2_mag_q),
    .entry_i(t3_entry_q), .refl_i(refl_q), .entry_o(shaded_entry));

  // --- the datapath -------------------------------------------------------
  logic [31:0]           entry_f;                    // from the fault block below
  logic [4*AccWidth-1:0] acc_xor, acc_set, acc_clr;
  logic [AccWidth-1:0] acc_a, acc_r, acc_g, acc_b;
  logic                dp_en, unused_sat, unused_opaque;
  assign stop_hit = !mip_on && 17'(acc_a) >= stop_at;  // a MIP ray never stops
  assign dp_en    = t3_valid_q && !stop_hit;
  vrc_datapath #(.AccWidth(AccWidth)) u_datapath (
    .clk_i, .rst_ni, .clear_i(cap_q || start), .en_i(dp_en), .entry_i(entry_f),
    .round_i(round), .acc_a_o(acc_a), .acc_r_o(acc_r), .acc_g_o(acc_g), .acc_b_o(acc_b),
    .sat_o(unused_sat), .opaque_o(unused_opaque)
`ifdef VRC_FAULT
    ,
    .fault_xor_i(acc_xor), .fault_set_i(acc_set), .fault_clr_i(acc_clr)
`endif
  );

  // --- the fault block and the probes (test ports) ------------------------
  // The entry a fault strikes is the one the datapath takes: the table's, or
  // with shading the shaded entry (vrc_rc_shade).
  vrc_rc_fault #(.AccWidth(AccWidth)) u_fault (
    .reg_i(fault_reg_i), .kind_i(fault_kind_i), .bit_i(fault_bit_i),
    .stop_at_i(stop_at_r), .basis_i(basis_r), .range_i(range_r), .occ_skip_i(occ_skip_r),
    .vox_i(ca_vox_r), .entry_i(shaded_entry), .stop_at_o(stop_at),
    .basis_o({d, v, u}), .range_o({k_hi, k_lo, v_lo, u_lo}), .occ_skip_o(occ_skip),
    .vox_o(ca_vox), .entry_o(entry_f), .acc_xor_o(acc_xor), .acc_set_o(acc_set),
    .acc_clr_o(acc_clr));
  assign probe_take_o  = dp_en;
  assign probe_pix_o   = t3_pix_q;
  assign probe_entry_o = entry_f;
  assign probe_acc_o   = {acc_a, acc_r, acc_g, acc_b};

  // --- the pixel writer ---------------------------------------------------
  // With the values (MIP, MinIP): a third write, m of pixel p into the half
  // (bank A for even p) of SRAM word RC_IMAGE_WORD + 2 n + p / 2.
  typedef enum logic [1:0] { WrIdle, WrSecond, WrValue } wr_e;
  wr_e            wr_q;
  logic [PXW-1:0] next_pix_q, wr_pix_q;
  // The pixels are numbered in the rays' order (next_pix_q); wr_p is the
  // SRAM pixel index of number next_pix_q (vrc_rc_pixorder), stepped as a
  // pixel's last word (the second, or with the values its value) is written.
  logic [PXW-1:0] wr_p;
  logic [31:0]    wr_hi_q;
  logic [15:0]    wr_m_q;
  logic [17:0]    val_addr;
  logic [PXW:0]   npix;
  logic [15:0]    inflight_q;
  logic           drained, wr_zero, wr_take, wr_start, wr_step;
  assign npix = (PXW + 1)'(32'(width) * 32'(height));
  assign drained = rg_seen_done_q && !rg_busy && !rg_start_q && !f_valid_q && !p_valid_q &&
                   inflight_q == '0 && !t1_valid_q && !t2_valid_q && !t3_valid_q && !cap_q;
  // A pixel before the next ray's (or, drained, before the image's end) had
  // no sample: zeros. Otherwise the next ray's accumulators.
  assign wr_take  = wr_q == WrIdle && pb_valid_q && next_pix_q == pb_pix_q;
  assign wr_zero  = wr_q == WrIdle && !wr_take &&
                    ((pb_valid_q && next_pix_q < pb_pix_q) ||
                     (!pb_valid_q && drained && {1'b0, next_pix_q} < npix));
  assign wr_start = frame_q && (wr_take || wr_zero) && !refl_busy;
  assign val_addr = 18'(ImageWord) + {npix, 1'b0} + {3'd0, wr_p[PXW-1:1]};
  assign wr_want  = wr_start || wr_q != WrIdle;
  assign done_set = frame_q && drained && wr_q == WrIdle && !pb_valid_q &&
                    {1'b0, next_pix_q} == npix;
  // (A net, not the port's expression: Icarus 11 takes enum names in a port
  // connection for implicit wires.)
  assign wr_step  = frame_q && ((wr_q == WrSecond && !vals_on) || wr_q == WrValue);
  vrc_rc_pixorder #(.Strips(RayStrips), .StripLog2(StripLog2), .PXW(PXW)) u_pixorder (
    .clk_i, .rst_ni, .width_i(width), .height_i(height), .start_i(start),
    .step_i(wr_step), .p_o(wr_p));

  // --- the SRAM pins: from registers only ---------------------------------
  logic [16:0] s_addr_q;
  logic        s_ce_n_q, s_oe_n_q, s_we_n_q;
  logic [31:0] s_dq_q;
  logic [1:0]  s_bank_q;  // the banks an access enables: {A, B}
  localparam logic [16:0] ReflWord = 17'(vrc_rc_pkg::RC_REFL_WORD);
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      s_bank_q <= 2'b11;
      s_addr_q <= '0;
      s_ce_n_q <= 1'b1;
      s_oe_n_q <= 1'b1;
      s_we_n_q <= 1'b1;
      s_dq_q <= '0;
    end else begin
      s_ce_n_q <= 1'b1;
      s_oe_n_q <= 1'b1;
      s_we_n_q <= 1'b1;
      s_bank_q <= 2'b11;
      if (!frame_q) begin
        if (win_req) begin
          s_addr_q <= win_addr;
          s_ce_n_q <= 1'b0;
          s_oe_n_q <= win_we;
          s_we_n_q <= !win_we;
          s_dq_q <= win_wdata;
        end
      end else if (wr_start) begin
        s_addr_q <= ImageWord + {wr_p, 1'b0};
        s_ce_n_q <= 1'b0;
        s_we_n_q <= 1'b0;
        s_dq_q <= wr_take ? pb_data_q[63:32] : 32'd0;
      end else if (wr_q == WrSecond) begin
        s_addr_q <= ImageWord + {wr_p, 1'b1};
        s_ce_n_q <= 1'b0;
        s_we_n_q <= 1'b0;
        s_dq_q <= wr_hi_q;
      end else if (wr_q == WrValue) begin
        s_addr_q <= val_addr[16:0];
        s_ce_n_q <= 1'b0;
        s_we_n_q <= 1'b0;
        s_bank_q <= wr_p[0] ? 2'b01 : 2'b10;
        s_dq_q <= {wr_m_q, wr_m_q};
      end else if (t_look) begin
        s_addr_q <= {1'b0, t_value};
        s_ce_n_q <= 1'b0;
        s_oe_n_q <= 1'b0;
      end else if (refl_busy && !t1_dir_q[14]) begin
        s_addr_q <= ReflWord + 17'(t1_dir_q[13:1]);
        s_ce_n_q <= 1'b0;
        s_oe_n_q <= 1'b0;
      end
    end
  end
  assign sram_a_addr_o  = s_addr_q;
  assign sram_a_ce_no   = s_ce_n_q || !s_bank_q[1];
  assign sram_a_oe_no   = s_oe_n_q;
  assign sram_a_we_no   = s_we_n_q;
  assign sram_a_dq_o    = s_dq_q[31:16];
  assign sram_a_dq_oe_o = !s_we_n_q;
  assign sram_b_addr_o  = s_addr_q;
  assign sram_b_ce_no   = s_ce_n_q || !s_bank_q[0];
  assign sram_b_oe_no   = s_oe_n_q;
  assign sram_b_we_no   = s_we_n_q;
  assign sram_b_dq_o    = s_dq_q[15:0];
  assign sram_b_dq_oe_o = !s_we_n_q;

  // --- the frame's registers ----------------------------------------------
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      frame_q <= 1'b0;
      flush_q <= 1'b0;
      rg_start_q <= 1'b0;
      rg_seen_done_q <= 1'b0;
      rg_pix_q <= '0;
      rg_seen_in_q <= 1'b0;
      f_valid_q <= 1'b0;
      f_inside_q <= 1'b0;
      f_end_q <= 1'b0;
      f_pix_q <= '0;
      f_cell_q <= '0;
      f_frac_q <= '0;
      p_valid_q <= 1'b0;
      p_end_q <= 1'b0;
      p_pix_q <= '0;
      p_cell_q <= '0;
      p_frac_q <= '0;
      inflight_q <= '0;
      bubble_q <= 1'b0;
      t1_valid_q <= 1'b0;
      t1_end_q <= 1'b0;
      t1_pix_q <= '0;
      t2_valid_q <= 1'b0;
      t2_end_q <= 1'b0;
      t2_pix_q <= '0;
      t3_valid_q <= 1'b0;
      t3_end_q <= 1'b0;
      t3_pix_q <= '0;
      t1_val_q <= '0;
      t2_val_q <= '0;
      t3_val_q <= '0;
      comp_m_q <= '0;
      t1_dir_q <= '0;
      t1_mag_q <= '0;
      t2_mag_q <= '0;
      t2_dir_odd_q <= 1'b0;
      t2_dir_zero_q <= 1'b0;
      t3_entry_q <= '0;
      refl_q <= 16'h8000;
      pb_m_q <= '0;
      wr_m_q <= '0;
      entry_q <= '0;
      cap_q <= 1'b0;
      comp_pix_q <= '0;
      pb_valid_q <= 1'b0;
      pb_pix_q <= '0;
      pb_data_q <= '0;
      wr_q <= WrIdle;
      wr_pix_q <= '0;
      wr_hi_q <= '0;
      next_pix_q <= '0;
      cnt_cycles_q <= '0;
      cnt_samples_q <= '0;
      cnt_beats_q <= '0;
    end else begin
      flush_q <= start;
      rg_start_q <= start;
      if (start) begin
        frame_q <= 1'b1;
        rg_seen_done_q <= 1'b0;
        rg_pix_q <= '0;
        rg_seen_in_q <= 1'b0;
        next_pix_q <= '0;
        cnt_cycles_q <= '0;
        cnt_samples_q <= '0;
        cnt_beats_q <= '0;
      end else if (frame_q) begin
        cnt_cycles_q <= cnt_cycles_q + 32'd1;
      end
      if (done_set) frame_q <= 1'b0;
      if (rg_done) rg_seen_done_q <= 1'b1;
      if (rg_fire && !start) rg_seen_in_q <= !rg_end && (rg_seen_in_q || rg_inside);
      // The generator's beats into F.
      if (rg_fire) begin
        cnt_beats_q <= cnt_beats_q + 32'd1;
        if (rg_end) rg_pix_q <= rg_pix_q + 1'b1;
      end
      if (rg_ready) begin
        f_valid_q <= rg_valid;
        f_inside_q <= rg_inside;
        f_end_q <= rg_end;
        f_pix_q <= rg_pix_q;
        f_cell_q <= rg_cell9;
        f_frac_q <= rg_frac;
      end
      // P.
      if (f_take && f_sample) begin
        p_valid_q <= 1'b1;
        p_end_q <= f_end_q;
        p_pix_q <= f_pix_q;
        p_cell_q <= f_cell_q;
        p_frac_q <= f_frac_q;
      end else if (p_fire) begin
        p_valid_q <= 1'b0;
      end
      inflight_q <= inflight_q + 16'(p_fire) - 16'(t_fire);
      // The table.
      bubble_q <= t_fire && i_tag[PXW];
      t1_valid_q <= t_look;
      t1_end_q <= i_tag[PXW];
      t1_pix_q <= i_tag[PXW-1:0];
      t1_val_q <= t_value;
      t1_dir_q <= i_dir;
      t1_mag_q <= i_mag;
      t2_valid_q <= t1_valid_q;
      t2_end_q <= t1_end_q;
      t2_pix_q <= t1_pix_q;
      t2_val_q <= t1_val_q;
      t2_mag_q <= t1_mag_q;
      t2_dir_odd_q <= t1_dir_q[0];
      t2_dir_zero_q <= t1_dir_q[14];
      if (t1_valid_q) entry_q <= {sram_a_dq_i, sram_b_dq_i};
      t3_valid_q <= t2_valid_q;
      t3_end_q <= t2_end_q;
      t3_pix_q <= t2_pix_q;
      t3_val_q <= t2_val_q;
      if (t2_valid_q) begin
        t3_entry_q <= entry_q;
        refl_q <= t2_dir_zero_q ? refl_zero : (t2_dir_odd_q ? sram_b_dq_i : sram_a_dq_i);
      end
      // The datapath: a sample taken, a ray's end captured the clock after.
      // Samples composited; a MIP's, the samples it read.
      if (mip_on ? t_fire : dp_en) cnt_samples_q <= cnt_samples_q + 32'd1;
      if (t3_valid_q) begin
        comp_pix_q <= t3_pix_q;
        comp_m_q <= t3_val_q;
      end
      cap_q <= t3_valid_q && t3_end_q;
      if (cap_q) begin
        pb_valid_q <= 1'b1;
        pb_pix_q <= comp_pix_q;
        pb_m_q <= comp_m_q;
        pb_data_q <= {16'(acc_r), 16'(acc_g), 16'(acc_b), 16'(acc_a)};
      end
      // The writer.
      if (wr_start) begin
        wr_q <= WrSecond;
        wr_pix_q <= wr_take ? pb_pix_q : next_pix_q;
        wr_hi_q <= wr_take ? pb_data_q[31:0] : 32'd0;
        wr_m_q <= wr_take ? pb_m_q : 16'd0;
        if (wr_take) pb_valid_q <= 1'b0;
      end else if (wr_q == WrSecond && vals_on) begin
        wr_q <= WrValue;
      end else if (wr_q != WrIdle) begin
        wr_q <= WrIdle;
        next_pix_q <= wr_pix_q + 1'b1;
      end
    end
  end

  logic unused_ok;
  assign unused_ok = ^{unused_rg_last, unused_rg_i, unused_rg_j, 
                       unused_rg_first, unused_rg_fend, unused_occ_valid, unused_sdram_busy,
                       unused_perr, unused_sat, unused_opaque, cnt_hits, rg_cell[47:41],
                       rg_cell[31:25], rg_cell[15:9], t2_end_q, t3_end_q, val_addr[17]
`ifndef VRC_FAULT
                       , acc_xor, acc_set, acc_clr
`endif
                       };

`ifdef VRC_ASSERT
  // A sample never reaches the datapath while its pixel's capture is due,
  // and no pixel is written past the image.
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (rst_ni) begin
      assert (!(cap_q && t3_valid_q)) else $error("vrc_rc_top: a sample in the capture clock");
      assert (!(refl_busy && wr_q != WrIdle))
        else $error("vrc_rc_top: the reflectance read met the pixel writer");
      assert (!(t_look && wr_q != WrIdle))
        else $error("vrc_rc_top: the table read met the pixel writer");
      assert (!(wr_start && {1'b0, wr_take ? pb_pix_q : next_pix_q} >= npix))
        else $error("vrc_rc_top: pixel past the image");
    end
  end
`endif
endmodule : vrc_rc_top
