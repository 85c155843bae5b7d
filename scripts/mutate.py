#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""make mutate: single mutations of rtl/ and host/core/datapath.*, one at a time.

Each mutant is one small change (an expression pattern and its replacement,
matched as a regular expression, so that unrelated edits of a file do not
break it) applied to a scratch copy of the tree under OUT/tree, never to the
worktree. The copy is refreshed from the worktree before each mutant. Then
the fast tests that should catch it run, cheapest first, until one fails:

  datapath_unit  tests/host/core/datapath_test.cc against the mutated
                 host/core/datapath.h (g++ and GoogleTest, seconds)
  anchor_tb      the contract's anchor table under Icarus
                 (tests/cross_sim/vrc_anchor_tb.sv, vrc_datapath at B = 8,
                 12, 16)
  xsim_single    scripts/cross_sim.sh --quick, single core at B = 8 and 12
                 (vrc_top and vrc_datapath against the C++ model, through
                 the bus), vectors from the unmutated build's gen_vectors
  xsim_il        the same for the interleaved core (rtl/il/)
  imp_tb         the improved core's shading and MIP anchors under Icarus
                 (tests/cross_sim/vrc_imp_shade_tb.sv, vrc_imp_top at B = 8,
                 12, 16)
  sdram_sva      the SDRAM controller under Icarus with random requests and
                 only its RTL protocol checker (rtl/raycast/vrc_rc_sdram_check.sv,
                 tests/raycast/sdram_check.sh), seed 1: a kill here is the
                 checker's
  sdram_ctrl     the SDRAM controller (rtl/raycast/vrc_rc_sdram.sv) Verilated
                 with tests/raycast/sdram_ctrl_test.cc against the chip model
                 and its checker (sim/sdram/), seed 1
  rc_front_tb    the ray-casting front end under Icarus
                 (tests/cross_sim/vrc_rc_front_tb.sv: interpolator, gradient
                 and its indices, ray generator against the contract in SV)
  rc_top_xsim    the whole ray-casting core under Icarus replaying one frame
                 and its refused accesses as the unmutated build's Verilated
                 board made them (scripts/rc_cross_sim.sh, the build's
                 rc_xsim_record): every read and the clock count compared

A mutant is killed when one of its tests fails; the report names the test
and its command. A mutant whose pattern matches nothing (or not exactly the
expected number of times) is an ERROR, not a survivor: the script exits 2.

Writes OUT/report.json: {"mutants": N, "killed": K, "survivors": [...],
"errors": [...], "results": [...]}.

Usage: scripts/mutate.py [--only ID[,ID...]] [--out DIR] [--gen GEN_VECTORS]
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# id, file, [(regex, replacement)], tests to try in order, what it models.
# Each regex must match exactly once in the file (count given otherwise).
RTL_SINGLE = ["anchor_tb", "xsim_single"]
RTL_TOP = ["xsim_single"]
RTL_IL = ["xsim_il"]
HOST = ["datapath_unit"]
RTL_IMP = ["imp_tb"]
RC_CACHE = ["rc_cache"]
SDRAM = ["sdram_sva", "sdram_ctrl"]
SDRAM_RTL = "rtl/raycast/vrc_rc_sdram.sv"
RTL_RC = ["rc_front_tb"]
RC_TOP = ["rc_top_xsim"]
RC_REGS = "rtl/raycast/vrc_rc_regs.sv"

MUTANTS = [
    # --- the opacity accumulator: subtractor, multiplier 1, A <= A + w
    ("opacity_shift_7_to_6", "rtl/vrc_opacity_acc.sv",
     [(r"prod\[AccWidth\+6:7\]", "prod[AccWidth+5:6]")], RTL_SINGLE,
     "w = (t a + h) >> 6 instead of >> 7"),
    ("opacity_round_dropped", "rtl/vrc_opacity_acc.sv",
     [(r"round_i, 6'b0\}", "1'b0, 6'b0}")], RTL_SINGLE,
     "the weight's rounding constant dropped"),
    ("opacity_round_doubled", "rtl/vrc_opacity_acc.sv",
     [(r"\{\{\(AccWidth \+ 1\)\{1'b0\}\}, round_i, 6'b0\}",
       "{{AccWidth{1'b0}}, round_i, 7'b0}")], RTL_SINGLE,
     "the weight's rounding constant 128 instead of 64"),
    ("opacity_subtractor_constant", "rtl/vrc_opacity_acc.sv",
     [(r"ONE = One32\[AccWidth-1:0\];", "ONE = One32[AccWidth-1:0] - 1'b1;")], RTL_SINGLE,
     "the subtractor's hard-wired constant ONE - 1"),
    ("opacity_enable_inverted", "rtl/vrc_opacity_acc.sv",
     [(r"else if \(en_i\)", "else if (!en_i)")], RTL_SINGLE,
     "the opacity accumulator's enable inverted"),
    ("opacity_clear_ignored", "rtl/vrc_opacity_acc.sv",
     [(r"else if \(clear_i\)", "else if (1'b0)")], RTL_SINGLE,
     "the opacity accumulator ignores clear"),
    ("opacity_sum_wraps_at_bminus1", "rtl/vrc_opacity_acc.sv",
     [(r"assign acc_sum = sum\[AccWidth-1:0\];",
       "assign acc_sum = {1'b0, sum[AccWidth-2:0]};")], RTL_SINGLE,
     "A + w loses its top bit (A can never reach ONE)"),
    # --- a colour accumulator: C <= min(C + ((w X + h) >> 7), 2^B - 1)
    ("colour_shift_7_to_6", "rtl/vrc_color_acc.sv",
     [(r"prod\[AccWidth\+6:7\]", "prod[AccWidth+5:6]")], RTL_SINGLE,
     "increment (w X + h) >> 6 instead of >> 7"),
    ("colour_round_dropped", "rtl/vrc_color_acc.sv",
     [(r"round_i, 6'b0\}", "1'b0, 6'b0}")], RTL_SINGLE,
     "the colour increments' rounding constant dropped"),
    ("colour_round_doubled", "rtl/vrc_color_acc.sv",
     [(r"\{\{\(AccWidth \+ 1\)\{1'b0\}\}, round_i, 6'b0\}",
       "{{AccWidth{1'b0}}, round_i, 7'b0}")], RTL_SINGLE,
     "the colour rounding constant 128 instead of 64"),
    ("colour_clamp_off_by_one", "rtl/vrc_color_acc.sv",
     [(r"sat \? \{AccWidth\{1'b1\}\}", "sat ? {{(AccWidth-1){1'b1}}, 1'b0}")],
     RTL_SINGLE, "the clamp holds 2^B - 2 instead of 2^B - 1"),
    ("colour_clamp_removed", "rtl/vrc_color_acc.sv",
     [(r"assign clamped = sat \? \{AccWidth\{1'b1\}\} : sum\[AccWidth-1:0\];",
       "assign clamped = sum[AccWidth-1:0];")], RTL_SINGLE,
     "no clamp: the colour accumulator wraps"),
    ("colour_enable_inverted", "rtl/vrc_color_acc.sv",
     [(r"else if \(en_i\)", "else if (!en_i)")], RTL_SINGLE,
     "the colour accumulators' enable inverted"),
    ("colour_sat_flag_lost", "rtl/vrc_color_acc.sv",
     [(r"assign sat_o = en_i & sat;", "assign sat_o = 1'b0;")], RTL_TOP,
     "the saturation flag never raised"),
    # --- the datapath: which operand goes where
    ("datapath_red_green_swapped", "rtl/vrc_datapath.sv",
     [(r"\.color_i \(entry_i\[23:16\]\)", ".color_i (entry_i[@G@])"),
      (r"\.color_i \(entry_i\[15:8\]\)", ".color_i (entry_i[23:16])"),
      (r"entry_i\[@G@\]", "entry_i[15:8]")], RTL_SINGLE,
     "red and green channels swapped"),
    ("datapath_alpha_byte", "rtl/vrc_datapath.sv",
     [(r"\.alpha_i \(entry_i\[31:24\]\)", ".alpha_i ({1'b0, entry_i[31:25]})")],
     RTL_SINGLE, "the opacity byte shifted (a / 2)"),
    ("datapath_opaque_flag", "rtl/vrc_datapath.sv",
     [(r"assign opaque_o = \(acc_a_o == ONE\);",
       "assign opaque_o = (acc_a_o >= ONE - 1);")], RTL_TOP,
     "STATUS.opaque one early"),
    # --- the rest of the single core: voxel register, SRAM, bus
    ("voxel_count_no_clear", "rtl/vrc_voxel_reg.sv",
     [(r"if \(clear_i\) begin", "if (1'b0) begin")], RTL_TOP,
     "SAMPLES not cleared by CLEAR"),
    ("voxel_address_bit", "rtl/vrc_voxel_reg.sv",
     [(r"voxel_q <= voxel_i;", "voxel_q <= {voxel_i[15:1], 1'b0};")], RTL_TOP,
     "the LUT address loses bit 0 (ray traversal off by one voxel value)"),
    ("sram_banks_swapped", "rtl/vrc_sram_if.sv",
     [(r"rdata_q <= \{sram_a_dq_i, sram_b_dq_i\};",
       "rdata_q <= {sram_b_dq_i, sram_a_dq_i};")], RTL_TOP,
     "SRAM banks A and B swapped on read"),
    ("bus_acc_rg_swapped", "rtl/vrc_bus_if.sv",
     [(r"reg_rdata = \{acc_r16, acc_g16\};", "reg_rdata = {acc_g16, acc_r16};")],
     RTL_TOP, "ACC_RG reads Cg, Cr"),
    ("bus_round_bit", "rtl/vrc_bus_if.sv",
     [(r"round_q <= bus_wdata_i\[0\];", "round_q <= bus_wdata_i[1];")], RTL_TOP,
     "CTRL's rounding bit read from bit 1"),
    # --- the interleaved core
    ("il_weight_shift", "rtl/il/vrc_datapath_il.sv",
     [(r"assign weight = w_prod\[W\+6:7\];", "assign weight = w_prod[W+5:6];")],
     RTL_IL, "interleaved weight >> 6"),
    ("il_round_constant_lost", "rtl/il/vrc_il_mul.sv",
     [(r"pp\[7\*W \+: W\], round_i\}", "pp[7*W +: W], 1'b0}")], RTL_IL,
     "the pipelined multiplier drops + 64"),
    ("il_blue_clamp", "rtl/il/vrc_datapath_il.sv",
     [(r"assign new_b = sum_b\[W\] \? MAX : sum_b\[W-1:0\];",
       "assign new_b = sum_b[W-1:0];")], RTL_IL,
     "interleaved blue channel not clamped"),
    ("il_subtractor", "rtl/il/vrc_datapath_il.sv",
     [(r"t_t_q     <= ONE - e_a;", "t_t_q     <= ONE - e_a - 1'b1;")], RTL_IL,
     "interleaved subtractor off by one"),
    # --- the improved core's shading stage and MIP modes (issue 28)
    ("shade_specular_256", "rtl/improved/vrc_shade_color.sv",
     [(r"assign specular = \{1'b0, fs_i, 8'b0\} - \{9'b0, fs_i\};",
       "assign specular = {1'b0, fs_i, 8'b0};")], RTL_IMP,
     "the specular term 256 Fs instead of 255 Fs"),
    ("shade_colour_round_dropped", "rtl/improved/vrc_shade_color.sv",
     [(r"\{10'b0, round_i, 6'b0\}", "{10'b0, 1'b0, 6'b0}")], RTL_IMP,
     "the shaded colour's rounding constant dropped"),
    ("shade_colour_clamp_removed", "rtl/improved/vrc_shade_color.sv",
     [(r"\(sum\[16:15\] != 2'b00\) \? 8'hff : sum\[14:7\]", "sum[14:7]")], RTL_IMP,
     "no clamp at 255: the shaded colour wraps"),
    ("shade_colour_clamp_half", "rtl/improved/vrc_shade_color.sv",
     [(r"sum\[16:15\] != 2'b00", "sum[16] != 1'b0")], RTL_IMP,
     "the clamp misses 256..511"),
    ("shade_opacity_shift_6", "rtl/improved/vrc_shade_opacity.sv",
     [(r"assign alpha_o     = sum\[14:7\];", "assign alpha_o     = sum[13:6];")], RTL_IMP,
     "a' = (a Fg + h) >> 6"),
    ("shade_opacity_round_dropped", "rtl/improved/vrc_shade_opacity.sv",
     [(r"\{9'b0, round_i, 6'b0\}", "{9'b0, 1'b0, 6'b0}")], RTL_IMP,
     "the shaded opacity's rounding constant dropped"),
    ("gtable_clamp_removed", "rtl/improved/vrc_imp_gtable.sv",
     [(r"assign stored = \(wdata_i > 8'd128\) \? 8'd128 : wdata_i;",
       "assign stored = wdata_i;")], RTL_IMP,
     "the gradient-opacity table stores an Fg above 128"),
    ("stream_refl_zero_ignored", "rtl/improved/vrc_imp_stream.sv",
     [(r"\(dir_q\[14\] \? refl_zero_i : refl_dq_i\)", "refl_dq_i")], RTL_IMP,
     "the zero gradient's entry read from SRAM, not REFL_ZERO"),
    ("stream_fg_ignored", "rtl/improved/vrc_imp_stream.sv",
     [(r"assign fg_eff      = use_fg \? fg_i : 8'd128;", "assign fg_eff      = 8'd128;")],
     RTL_IMP, "the gradient-opacity table never read"),
    ("stream_blue_hi_factors", "rtl/improved/vrc_imp_stream.sv",
     [(r"(u_shade_b \(\n    \.color_i\(lut_dq_i\[7:0\]\),\n    \.fd_i   \()refl_q",
       "u_shade_b (\n    .color_i(lut_dq_i[7:0]),\n    .fd_i   (refl_cur")], RTL_IMP,
     "blue's Fd taken from the LO clock's bank B pins, not the register"),
    ("stream_dir_bits", "rtl/improved/vrc_imp_stream.sv",
     [(r"cur_shaded \? cur_q\[30:16\]", "cur_shaded ? cur_q[29:15]")], RTL_IMP,
     "the direction index read one bit low"),
    ("stream_mip_is_minip", "rtl/improved/vrc_imp_stream.sv",
     [(r"\(mip \? \(voxel_q > m_q\)", "(mip ? (voxel_q < m_q)")], RTL_IMP,
     "MIP keeps the minimum"),
    ("stream_m_carried_over", "rtl/improved/vrc_imp_stream.sv",
     [(r"m_first_q <= last;", "m_first_q <= 1'b0;")], RTL_IMP,
     "m not restarted at a ray's start"),
    ("stream_mip_gopac", "rtl/improved/vrc_imp_stream.sv",
     [(r"assign use_fg      = gopac_i && shaded_q && composite;",
       "assign use_fg      = gopac_i && shaded_q;")], RTL_IMP,
     "gradient opacity applies to m's entry in MIP"),
    ("sram_mip_m_word", "rtl/improved/vrc_imp_sram_if.sv",
     [(r"3'd4:    pix_word = pix_m_q;", "3'd4:    pix_word = 16'd0;")], RTL_IMP,
     "the image lacks m"),
    ("sram_writer_ignores_refl", "rtl/improved/vrc_imp_sram_if.sv",
     [(r"assign pix_go   = pix_busy_q && !refl_req_i;", "assign pix_go   = pix_busy_q;")],
     RTL_IMP, "the pixel writer writes during a reflectance read"),
    ("bus_sfifo_every_word", "rtl/improved/vrc_imp_bus_if.sv",
     [(r"assign sfifo_push   = is_sfifo && bus_addr_i\[2\];",
       "assign sfifo_push   = is_sfifo;")], RTL_IMP,
     "every shaded FIFO word pushes a sample"),
    ("bus_shade_bits_swapped", "rtl/improved/vrc_imp_bus_if.sv",
     [(r"reflect_q <= bus_wdata_i\[vrc_pkg::IMP_SHADE_REFLECT\];",
       "reflect_q <= bus_wdata_i[vrc_pkg::IMP_SHADE_GOPAC];")], RTL_IMP,
     "SHADE's reflectance bit read from the gradient-opacity bit"),
    # --- the ray-casting core's voxel cache, occupancy map and volume layout
    ("rc_cache_plus_brick_dropped", "rtl/raycast/vrc_rc_cache.sv",
     [(r"part_needed = \(q == c0\[1\]\) \|\| \(c0\[0\] && !clamp\);",
       "part_needed = (q == c0[1]);")], RC_CACHE,
     "a cell checks only its floor corner's brick, never the + neighbour's"),
    ("rc_cache_bank_brick", "rtl/raycast/vrc_rc_cache.sv",
     [(r"bank_brick = \(!p && c0\[0\]\)", "bank_brick = (p && c0[0])")], RC_CACHE,
     "a bank reads the + brick for the wrong voxel parity"),
    ("rc_cache_clamp_ignored", "rtl/raycast/vrc_rc_cache.sv",
     [(r"assign par\[0\] = b_x0_q\[0\] \^ \(n\[0\] && !b_clamp_q\[0\]\);",
       "assign par[0] = b_x0_q[0] ^ n[0];")], RC_CACHE,
     "corner x1 not clamped at the volume's last voxel"),
    ("rc_cache_tag_z_from_y", "rtl/raycast/vrc_rc_cache.sv",
     [(r"\{1'b1, fl_z\[BW-1:LZ\], fl_y\[BW-1:LY\]",
       "{1'b1, fl_y[BW-1:LY], fl_y[BW-1:LY]")], RC_CACHE,
     "a line's tag stores y's bits in place of z's"),
    ("rc_cache_stride_nbx_for_nby", "rtl/raycast/vrc_rc_cache.sv",
     [(r"24'\(nby\) \* 24'\(rq_z\)", "24'(nbx) * 24'(rq_z)")], RC_CACHE,
     "the brick address's z stride uses NBx for NBy"),
    ("rc_cache_base_ignored", "rtl/raycast/vrc_rc_cache.sv",
     [(r"\{cfg_base_i\[23:3\] \+ brick_index\[20:0\], 3'b000\}",
       "{3'b000, brick_index[20:0]}")], RC_CACHE,
     "the volume's base address ignored (and the burst not aligned)"),
    ("rc_cache_fill_line_of_request", "rtl/raycast/vrc_rc_cache.sv",
     [(r"assign bank_waddr = \{fl_z\[LZ-1:0\], fl_y\[LY-1:0\], fl_x\[LX-1:0\]\};",
       "assign bank_waddr = {rq_z[LZ-1:0], rq_y[LY-1:0], rq_x[LX-1:0]};")], RC_CACHE,
     "a returned burst written to the line of the request in flight, not its own"),
    ("rc_cache_misses_counted_as_hits", "rtl/raycast/vrc_rc_cache.sv",
     [(r"if \(hit\) cnt_hits_o <= cnt_hits_o \+ 1'b1;",
       "if (1'b1) cnt_hits_o <= cnt_hits_o + 1'b1;")], RC_CACHE,
     "the hit counter counts every cell"),
    ("rc_cache_bricks_floor", "rtl/raycast/vrc_rc_cache.sv",
     [(r"assign nbx = cfg_nx_i\[CW:1\] \+ CW'\(cfg_nx_i\[0\]\);",
       "assign nbx = cfg_nx_i[CW:1];")], RC_CACHE,
     "bricks an x row: floor(Nx / 2) instead of ceil"),
    ("rc_occ_x_y_swapped", "rtl/raycast/vrc_rc_cache_occ.sv",
     [(r"\{q_z0_i\[OB\+2:3\], q_y0_i\[OB\+2:3\], q_x0_i\[OB\+2:3\]\}",
       "{q_z0_i[OB+2:3], q_x0_i[OB+2:3], q_y0_i[OB+2:3]}")], RC_CACHE,
     "the occupancy map's block index with x and y swapped"),
    ("rc_layout_parity_order", "host/core/volume_layout.h",
     [(r"\+ \(x & 1\) \+ 2 \* \(y & 1\) \+ 4 \* \(z & 1\);",
       "+ 2 * (x & 1) + (y & 1) + 4 * (z & 1);")], RC_CACHE,
     "the host packs a brick's voxels y before x"),
    # --- the ray-casting core's SDRAM controller (issue 29)
    ("sdram_trcd_short", SDRAM_RTL,
     [(r"opening\[k\] \? gap\(TRCD\)", "opening[k] ? gap(TRCD - 1)")], SDRAM,
     "READ/WRITE one clock after ACTIVE (tRCD - 1)"),
    ("sdram_trp_short", SDRAM_RTL,
     [(r"closing\[k\] \? gap\(TRP\)", "closing[k] ? gap(TRP - 1)")], SDRAM,
     "ACTIVE one clock after PRECHARGE (tRP - 1)"),
    ("sdram_twr_ignored", SDRAM_RTL,
     [(r"gap\(GAP_WR_PRE\)", "gap(GAP_RD_PRE)")], SDRAM,
     "PRECHARGE after a write burst without tWR"),
    ("sdram_refresh_never", SDRAM_RTL,
     [(r"ref_pend_d = 1'b1;", "ref_pend_d = 1'b0;")], SDRAM,
     "no periodic AUTO REFRESH"),
    ("sdram_refresh_rows_open", SDRAM_RTL,
     [(r"if \(!ref_pre_done_q\) begin", "if (1'b0) begin")], SDRAM,
     "AUTO REFRESH without PRECHARGE ALL before it"),
    ("sdram_row_compare_dropped", SDRAM_RTL,
     [(r"assign row_hit = open_q\[cur_bank_q\] && \(row_q\[cur_bank_q\] == cur_row_q\);",
       "assign row_hit = open_q[cur_bank_q];")], SDRAM,
     "any open row is taken for a hit"),
    ("sdram_read_write_turnaround", SDRAM_RTL,
     [(r"GAP_RD_WR  = CasLatency \+ BL \+ 1;", "GAP_RD_WR  = CasLatency + BL - 2;")], SDRAM,
     "WRITE while the read data is still on DQ"),
    ("sdram_capture_early", SDRAM_RTL,
     [(r"if \(rpipe_v_q\[CasLatency\]\) begin", "if (rpipe_v_q[CasLatency-1]) begin")], SDRAM,
     "read data captured one clock early"),
    ("sdram_write_beats_short", SDRAM_RTL,
     [(r"wbeats_q <= 3'd7;", "wbeats_q <= 3'd6;")], SDRAM,
     "the eighth write word not driven"),
    ("sdram_init_one_refresh", SDRAM_RTL,
     [(r"if \(state_q == StInitRf1\) state_d = StInitRf2;",
       "if (state_q == StInitRf1) state_d = StInitMrs;")], SDRAM,
     "the power-up sequence with one AUTO REFRESH"),
    ("sdram_init_wait_short", SDRAM_RTL,
     [(r"init_cnt_q     <= InitW'\(INIT - 1\);", "init_cnt_q     <= InitW'(INIT / 2);")], SDRAM,
     "half the 100 us power-up wait"),
    ("sdram_unaligned_taken", SDRAM_RTL,
     [(r"assign take        = req_valid_i && take_ok && \(req_addr_i\[2:0\] == 3'b000\);",
       "assign take        = req_valid_i && take_ok;")], SDRAM,
     "an unaligned request reaches the memory"),
    # --- the ray-casting front end (rtl/raycast/, docs/RAYCAST.md)
    ("rc_leap_one_too_far", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"assign leap_n = \{1'b0, leap_c\} \+ 5'd1;", "assign leap_n = {1'b0, leap_c} + 5'd2;")],
     RTL_RC, "a leap one sample past the block's exit"),
    ("rc_leap_room_sign_swapped", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"room = \{4'd0, da\[17\] \? off : ~off\};", "room = {4'd0, da[17] ? ~off : off};")],
     RTL_RC, "a leap's room measured towards the wrong face of the block"),
    ("rc_leap_min_ignores_z", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"assign leap_c  = leap_s\[11:8\] < leap_xy \? leap_s\[11:8\] : leap_xy;",
       "assign leap_c  = leap_xy;")],
     RTL_RC, "a leap that does not look at z"),
    ("rc_leap_position_one_step", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"pos_q <= vadd\(pos_q, leap_d\);", "pos_q <= vadd(pos_q, vext(d_i));")],
     RTL_RC, "a leap moves k past the block but P one step"),
    ("rc_leap_divider_bit", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"for \(int b = 3; b >= 0; b--\) begin", "for (int b = 3; b >= 1; b--) begin")],
     RTL_RC, "the leap's division without its last quotient bit"),
    ("rc_lerp_shift", "rtl/raycast/vrc_rc_lerp.sv",
     [(r"assign sum   = \(a_ext <<< 8\) \+ prod;", "assign sum   = (a_ext <<< 7) + prod;")],
     RTL_RC, "a lerp's 256 a as 128 a"),
    ("rc_interp_round_half", "rtl/raycast/vrc_rc_interp.sv",
     [(r"\(SW\+24\)'\(1 << 23\)", "(SW+24)'(1 << 22)")], RTL_RC,
     "the value's rounding constant 2^22"),
    ("rc_interp_y_takes_fz", "rtl/raycast/vrc_rc_interp.sv",
     [(r"\.f_i\(fy_q\)", ".f_i(fz1_q)")], RTL_RC, "the y lerps weighted by fz"),
    ("rc_gidx_fold_wrong_abs", "rtl/raycast/vrc_rc_gidx.sv",
     [(r": gx\[GW-1\]  \? \{1'b0, ay\}", ": gx[GW-1]  ? {1'b0, ax}")], RTL_RC,
     "the lower half folded with |Gx| for |Gy|"),
    ("rc_gidx_no_clamp_127", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"ci      = qx_last\[7\] \? 7'd127 : qx_last\[6:0\];",
       "ci      = qx_last[6:0];")], RTL_RC, "i not clamped to 127"),
    ("rc_gidx_mag_shift", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"root >> \(bits - 5'd8\)", "root >> (bits - 5'd7)")], RTL_RC,
     "the magnitude shifted by r - 7"),
    ("rc_gidx_zero_index", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"\? 15'd16384 :", "? 15'd16383 :")], RTL_RC, "a zero gradient's index 16383"),
    ("rc_gidx_isqrt_strict", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"take  = op >= trial;", "take  = op > trial;")], RTL_RC,
     "the isqrt's step misses equality (perfect squares one low)"),
    ("rc_raygen_inside_strict", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"p >= lo_q16 && p <= hi_q16", "p >= lo_q16 && p < hi_q16")], RTL_RC,
     "the box's far face not inside"),
    ("rc_raygen_pixel_steps_v", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"\? vadd\(base_q, vext\(u_i\)\)", "? vadd(base_q, vext(v_i))")], RTL_RC,
     "the next pixel stepped by V"),
    ("rc_raygen_frac_bits", "rtl/raycast/vrc_rc_raygen.sv",
     [(r"assign frac_o\[8\*a \+: 8\]   = p\[15:8\];",
       "assign frac_o[8*a +: 8]   = p[16:9];")], RTL_RC, "the fraction one bit high"),
    # --- the ray-casting core's blocks (issue 29 item 6): lerp, interpolator,
    # gradient and its indices, occupancy map, SDRAM controller and checker
    ("rc_lerp_weight_signed", "rtl/raycast/vrc_rc_lerp.sv",
     [(r"assign f9    = \$signed\(\{1'b0, f_i\}\);", "assign f9    = $signed({f_i[7], f_i});")],
     RTL_RC, "a lerp's weight sign-extended (weights 128 .. 255 negative)"),
    ("rc_lerp_diff_reversed", "rtl/raycast/vrc_rc_lerp.sv",
     [(r"assign diff  = b_i - a_i;", "assign diff  = a_i - b_i;")], RTL_RC,
     "a lerp's difference a - b for b - a"),
    ("rc_interp_x_corners_swapped", "rtl/raycast/vrc_rc_interp.sv",
     [(r"\.a_i\(corner\[2\*k\*SW \+: SW\]\), \.b_i\(corner\[\(2\*k\+1\)\*SW \+: SW\]\)",
       ".a_i(corner[(2*k+1)*SW +: SW]), .b_i(corner[2*k*SW +: SW])")], RTL_RC,
     "the x lerps weight x1 by 256 - fx and x0 by fx"),
    ("rc_interp_z_weight_early", "rtl/raycast/vrc_rc_interp.sv",
     [(r"\.f_i\(fz2_q\)", ".f_i(fz1_q)")], RTL_RC,
     "the z lerp takes the next sample's fz (one stage early)"),
    ("rc_interp_unsigned_sign_extended", "rtl/raycast/vrc_rc_interp.sv",
     [(r"assign corner\[k\*SW \+: SW\] = \{1'b0, vox_i\[k\*VoxWidth \+: VoxWidth\]\};",
       "assign corner[k*SW +: SW] = {vox_i[k*VoxWidth+VoxWidth-1], vox_i[k*VoxWidth +: VoxWidth]};")],
     RTL_RC, "unsigned voxels sign-extended (values of 2^15 and up negative)"),
    ("rc_gidx_abs_z_dropped", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"az = gz\[GW-1\] \? -gze : gze;", "az = gze;")], RTL_RC,
     "|Gz| taken as Gz (the L1 norm wrong for negative z)"),
    ("rc_gidx_no_clamp_j", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"cj      = qy_last\[7\] \? 7'd127 : qy_last\[6:0\];",
       "cj      = qy_last[6:0];")], RTL_RC, "j not clamped to 127"),
    ("rc_gidx_mag_no_saturation", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"mag     = \(shifted > SQW'\(255\)\) \? 8'd255 : shifted\[7:0\];",
       "mag     = shifted[7:0];")], RTL_RC, "the magnitude index wraps above 255"),
    ("rc_gidx_div_strict", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"t = r >= dx;", "t = r > dx;")], RTL_RC,
     "the quotients' restoring step misses equality"),
    ("rc_gidx_sq_drops_z", "rtl/raycast/vrc_rc_gidx.sv",
     [(r"SQW'\(gx \* gx\) \+ SQW'\(gy \* gy\) \+ SQW'\(gz \* gz\)",
       "SQW'(gx * gx) + SQW'(gy * gy)")], RTL_RC, "|G|^2 without Gz^2"),
    ("rc_gradient_components_from_x", "rtl/raycast/vrc_rc_gradient.sv",
     [(r"assign corners\[k\*GW \+: GW\] = grad_i\[\(3\*k\+c\)\*GW \+: GW\];",
       "assign corners[k*GW +: GW] = grad_i[(3*k)*GW +: GW];")], RTL_RC,
     "every component interpolated from the corners' x component"),
    ("rc_occ_bit_select_even", "rtl/raycast/vrc_rc_cache_occ.sv",
     [(r"sel_q <= bit_index\[3:0\];", "sel_q <= {bit_index[3:1], 1'b0};")], RC_CACHE,
     "the occupancy bit of an odd block read from its even neighbour"),
    ("rc_occ_z_block_low", "rtl/raycast/vrc_rc_cache_occ.sv",
     [(r"\{q_z0_i\[OB\+2:3\],", "{q_z0_i[OB+1:2],")], RC_CACHE,
     "the block's z index from blocks of 4 voxels"),
    ("sdram_first_write_word", SDRAM_RTL,
     [(r"dq_q     <= cur_wdata_q\[15:0\];", "dq_q     <= cur_wdata_q[31:16];")], SDRAM,
     "a write burst's first beat drives the second word"),
    ("sdram_capture_short", SDRAM_RTL,
     [(r"cap_cnt_q  <= 4'd7;", "cap_cnt_q  <= 4'd6;")], SDRAM,
     "a read burst captured one word short"),
    ("sdram_trfc_short", SDRAM_RTL,
     [(r"assign cmd_cnt_d = issue_ref \? gap\(TRFC\)", "assign cmd_cnt_d = issue_ref ? gap(TRFC - 2)"),
      (r"'0, issue_ref \? gap\(TRFC\)", "'0, issue_ref ? gap(TRFC - 2)")], SDRAM,
     "the next command two clocks inside tRFC after AUTO REFRESH"),
    ("sdram_mode_burst4", SDRAM_RTL,
     [(r"CL_CODE, 1'b0, 3'b011\}", "CL_CODE, 1'b0, 3'b010}")], SDRAM,
     "LOAD MODE sets bursts of 4 (the controller moves 8)"),
    ("sdram_chk_trcd_loose", "rtl/raycast/vrc_rc_sdram_check.sv",
     [(r"since_act_q\[ba_i\*CW \+: CW\] < CW'\(TRCD\)\) v\[V_TRCD\]",
       "since_act_q[ba_i*CW +: CW] < CW'(TRCD - 1)) v[V_TRCD]")], ["sdram_sva"],
     "the checker lets READ/WRITE through one clock inside tRCD"),
    ("sdram_chk_dq_window_short", "rtl/raycast/vrc_rc_sdram_check.sv",
     [(r"since_rd_any_q <= CW'\(CasLatency \+ BL - 1\)\) v\[V_DQ\]",
       "since_rd_any_q <= CW'(CasLatency + BL - 2)) v[V_DQ]")], ["sdram_sva"],
     "the checker misses DQ contention on a read burst's last beat"),
    ("sdram_chk_refi_never", "rtl/raycast/vrc_rc_sdram_check.sv",
     [(r"if \(refi_on_q && !is_ref && since_ref_q >= CW'\(TREFI\)\)",
       "if (1'b0 && refi_on_q && !is_ref && since_ref_q >= CW'(TREFI))")], ["sdram_sva"],
     "the checker never flags a missing refresh"),
    ("sdram_chk_mode_bank_ignored", "rtl/raycast/vrc_rc_sdram_check.sv",
     [(r"\(a_i != MODE_WORD \|\| ba_i != 2'b00\)", "(a_i != MODE_WORD)")], ["sdram_sva"],
     "the checker takes LOAD MODE to any bank"),
    ("sdram_chk_twr_short", "rtl/raycast/vrc_rc_sdram_check.sv",
     [(r"CW'\(BL - 1 \+ TWR\)\) v\[V_TWR\]", "CW'(BL - 1 + TWR - 1)) v[V_TWR]")], ["sdram_sva"],
     "the checker lets PRECHARGE through one clock inside tWR"),
    ("rc_regs_unaligned_upload", RC_REGS,
     [(r"frame_i \|\| bus_wdata_i\[2:0\] != 3'd0 \|\|", "frame_i ||")], RC_TOP,
     "an UPLOAD address not a multiple of 8 taken"),
    ("rc_regs_start_in_frame", RC_REGS,
     [(r"frame_i \|\| !init_done_i \|\|", "!init_done_i ||")], RC_TOP,
     "a START while a frame runs taken"),
    ("rc_regs_occ_in_frame", RC_REGS,
     [(r"in_occ \? frame_i \|\| bus_addr_i\[16:13\] != 4'd0", "in_occ ? bus_addr_i[16:13] != 4'd0")],
     RC_TOP, "an occupancy word written while a frame runs"),
    ("rc_regs_read_only_writable", RC_REGS,
     [(r"!reg_writable \? 1'b1", "!reg_writable ? 1'b0")],
     RC_TOP, "a write to a read-only or unknown register not flagged"),
    ("rc_regs_perr_not_cleared", RC_REGS,
     [(r"if \(bus_wdata_i\[vrc_rc_pkg::RC_STATUS_PROTO_ERR\]\) perr_q <= 1'b0;",
       "if (1'b0) perr_q <= 1'b0;")], RC_TOP, "writing 1 to STATUS.PROTO_ERR does not clear it"),
    ("rc_regs_window_read_unflagged", RC_REGS,
     [(r"if \(\(wr && refuse\) \|\| \(rd && in_win && frame_i\)\) perr_q <= 1'b1;",
       "if (wr && refuse) perr_q <= 1'b1;")], RC_TOP,
     "a window read while a frame runs not flagged"),
    ("rc_regs_upload_past_end", RC_REGS,
     [(r"if \(up_next\[24\]\) up_ok_q <= 1'b0;", "if (1'b0) up_ok_q <= 1'b0;")], RC_TOP,
     "the upload wraps past the SDRAM's last word"),
    ("rc_regs_pixel_limit_doubled", RC_REGS,
     [(r": 30'\(vrc_rc_pkg::RC_PIXELS\);", ": 30'(2 * vrc_rc_pkg::RC_PIXELS);")],
     RC_TOP, "a START of more pixels than the SRAM holds taken"),
    ("model_shift_7_to_6", "host/core/datapath.h",
     [(r"const uint32_t w = \(t \* EntryA\(entry\) \+ h\) >> 7;",
       "const uint32_t w = (t * EntryA(entry) + h) >> 6;")], HOST,
     "the model's weight >> 6"),
    ("model_half_doubled", "host/core/datapath.h",
     [(r"\? 64u : 0u", "? 128u : 0u")], HOST, "the model's rounding constant 128"),
    ("model_clamp_off_by_one", "host/core/datapath.h",
     [(r"constexpr uint32_t Max\(\) const \{ return \(1u << bits\) - 1; \}",
       "constexpr uint32_t Max() const { return (1u << bits) - 2; }")], HOST,
     "the model's clamp at 2^B - 2"),
    ("model_green_from_blue", "host/core/datapath.h",
     [(r"c = acc\.g \+ \(\(w \* EntryG\(entry\) \+ h\) >> 7\);",
       "c = acc.g + ((w * EntryB(entry) + h) >> 7);")], HOST,
     "the model's green channel reads blue"),
    ("model_one_minus_one", "host/core/datapath.h",
     [(r"const uint32_t t = One\(\) - acc\.a;", "const uint32_t t = One() - acc.a - 1;")],
     HOST, "the model's subtractor off by one"),
]


def copy_tree(dst):
    """The worktree's sources (not build/, not .git) into dst, afresh."""
    if os.path.exists(dst):
        shutil.rmtree(dst)
    os.makedirs(dst)
    for d in ("rtl", "host", "tests", "scripts", "sim"):
        shutil.copytree(os.path.join(ROOT, d), os.path.join(dst, d),
                        ignore=shutil.ignore_patterns("node_modules", "build*"))


def apply(tree, path, edits):
    """Applies the edits in order; returns an error text or None."""
    full = os.path.join(tree, path)
    with open(full) as f:
        text = f.read()
    for pattern, repl in edits:
        text, n = re.subn(pattern, lambda _m, r=repl: r, text)
        if n != 1:
            return "pattern %r matched %d times in %s (expected once)" % (pattern, n, path)
    with open(full, "w") as f:
        f.write(text)
    return None


def commands(tree, out, gen):
    """The test commands, each run in the scratch tree."""
    dpt = os.path.join(out, "datapath_unit")
    return {
        "datapath_unit": (
            "g++ -std=c++17 -O1 -I{t} {t}/tests/host/core/datapath_test.cc {t}/host/core/datapath.cc "
            "-lgtest -lgtest_main -pthread -o {d} && VRC_SEED=1 {d} --gtest_brief=1"
        ).format(t=tree, d=dpt),
        "anchor_tb": (
            "iverilog -g2012 -DVRC_ASSERT -s vrc_anchor_tb -o {o}/anchor.vvp "
            "{t}/rtl/vrc_pkg.sv {t}/rtl/vrc_opacity_acc.sv {t}/rtl/vrc_color_acc.sv {t}/rtl/vrc_datapath.sv "
            "{t}/tests/cross_sim/vrc_anchor_tb.sv && vvp -n {o}/anchor.vvp | "
            "tee {o}/anchor.log && grep -q 'anchors agree' {o}/anchor.log && "
            "! grep -q MISMATCH {o}/anchor.log"
        ).format(t=tree, o=out),
        "xsim_single": (
            "VRC_SEED=19 VRC_XSIM_WIDTHS='8 12' VRC_XSIM_RAYS=60 VRC_XSIM_CORES=single "
            "bash {t}/scripts/cross_sim.sh --quick {g} {o}/xsim"
        ).format(t=tree, g=gen, o=out),
        "imp_tb": (
            "for w in 8 12 16; do iverilog -g2012 -DVRC_ASSERT -I {t}/tests/cross_sim "
            "-P vrc_imp_shade_tb.AccWidth=$w -s vrc_imp_shade_tb -o {o}/imp$w.vvp "
            "$(sed 's|^|{t}/rtl/|' {t}/rtl/improved/vrc_imp_files.f) "
            "{t}/tests/cross_sim/vrc_imp_shade_tb.sv && vvp -n {o}/imp$w.vvp > {o}/imp$w.log && "
            "grep -q 'imp shading agrees' {o}/imp$w.log && ! grep -qE 'MISMATCH|ERROR' {o}/imp$w.log "
            "|| exit 1; done"
        ).format(t=tree, o=out),
        "rc_cache": (
            "bash {t}/scripts/raycast_cache_check.sh {t} {b} {o}/rc"
        ).format(t=tree, b=os.path.join(ROOT, "build"), o=out),
        "sdram_sva": (
            "VRC_SEED=1 bash {t}/tests/raycast/sdram_check.sh {t} {o}/sdram_sva 30000"
        ).format(t=tree, o=out),
        "sdram_ctrl": (
            "rm -rf {o}/sdram_obj && verilator --cc --exe --build -j 2 -O1 --x-assign fast "
            "--x-initial fast --assert +define+VRC_ASSERT --Mdir {o}/sdram_obj --prefix Vvrc_rc_sdram "
            "--top-module vrc_rc_sdram -CFLAGS '-std=c++17 -O1 -I{t}' {t}/rtl/raycast/vrc_rc_sdram_check.sv {t}/rtl/raycast/vrc_rc_sdram.sv "
            "{t}/tests/raycast/sdram_ctrl_test.cc {t}/sim/sdram/sdram.cc "
            "-LDFLAGS '-lgtest -lgtest_main -pthread' -o sdram_ctrl && "
            "VRC_SEED=1 {o}/sdram_obj/sdram_ctrl --gtest_brief=1"
        ).format(t=tree, o=out),
        "rc_front_tb": (
            "iverilog -g2012 -s vrc_rc_front_tb -o {o}/rc_front.vvp "
            "$(sed -n 's|^raycast/|{t}/rtl/raycast/|p' {t}/rtl/raycast/vrc_rc_front.f) "
            "{t}/tests/cross_sim/vrc_rc_front_tb.sv && vvp -n {o}/rc_front.vvp > {o}/rc_front.log && "
            "grep -q 'rc front agrees' {o}/rc_front.log && ! grep -q MISMATCH {o}/rc_front.log"
        ).format(t=tree, o=out),
        "rc_top_xsim": (
            "bash {t}/scripts/rc_cross_sim.sh {r} {o}/rc_xsim {t}"
        ).format(t=tree, r=os.path.join(ROOT, "build", "tests", "cross_sim", "rc_xsim_record"),
                 o=out),
        "xsim_il": (
            "VRC_SEED=19 VRC_XSIM_WIDTHS='8 12' VRC_XSIM_RAYS=60 VRC_XSIM_CORES=interleaved "
            "bash {t}/scripts/cross_sim.sh --quick {g} {o}/xsim"
        ).format(t=tree, g=gen, o=out),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", default="")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "mutate"))
    ap.add_argument("--gen", default=os.path.join(ROOT, "build", "tests", "cross_sim",
                                                  "gen_vectors"))
    args = ap.parse_args()
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    if not os.access(args.gen, os.X_OK):
        print("mutate: %s: no gen_vectors (cmake --build build --target gen_vectors)" % args.gen,
              file=sys.stderr)
        return 2
    only = set(filter(None, args.only.split(",")))
    known = {m[0] for m in MUTANTS}
    if only - known:
        print("mutate: --only: unknown mutant(s) %s" % ", ".join(sorted(only - known)),
              file=sys.stderr)
        return 2
    chosen = [m for m in MUTANTS if not only or m[0] in only]
    tree = os.path.join(out, "tree")
    results, survivors, errors = [], [], []
    killed = 0
    for mid, path, edits, tests, what in chosen:
        copy_tree(tree)
        err = apply(tree, path, edits)
        if err:
            print("mutate: %s: ERROR: %s" % (mid, err))
            errors.append({"id": mid, "file": path, "error": err})
            continue
        cmds = commands(tree, os.path.join(out, "run"), args.gen)
        os.makedirs(os.path.join(out, "run"), exist_ok=True)
        start = time.time()
        entry = {"id": mid, "file": path, "mutation": what, "killed": False}
        for test in tests:
            log = os.path.join(out, "%s.%s.log" % (mid, test))
            with open(log, "w") as f:
                rc = subprocess.call(cmds[test], shell=True, stdout=f, stderr=subprocess.STDOUT,
                                     cwd=tree, executable="/bin/bash")
            if rc != 0:
                entry.update(killed=True, killed_by=test, command=cmds[test], log=log)
                break
        entry["seconds"] = round(time.time() - start, 1)
        if entry["killed"]:
            killed += 1
            print("mutate: %-30s killed by %-13s (%5.1fs)  %s" % (mid, entry["killed_by"],
                                                                  entry["seconds"], what))
        else:
            entry["tests"] = [cmds[t] for t in tests]
            survivors.append(entry)
            print("mutate: %-30s SURVIVED %-14s (%5.1fs)  %s" % (mid, ",".join(tests),
                                                                  entry["seconds"], what))
        results.append(entry)
    shutil.rmtree(tree, ignore_errors=True)
    report = {"mutants": len(results), "killed": killed, "survivors": survivors,
              "errors": errors, "results": results}
    tmp = os.path.join(out, "report.json.tmp")
    with open(tmp, "w") as f:
        json.dump(report, f, indent=2)
    os.replace(tmp, os.path.join(out, "report.json"))
    print("mutate: %d mutants, %d killed, %d survived, %d errors -> %s" %
          (len(results), killed, len(survivors), len(errors), os.path.join(out, "report.json")))
    if errors:
        return 2
    return 0 if not survivors else 1


if __name__ == "__main__":
    sys.exit(main())
