// SPDX-License-Identifier: MIT
// The improved board's sequencer: takes entries from the voxel FIFO (two
// 16-bit voxels a word, low half first, or one for an odd tail; or one
// shaded sample with its direction and magnitude indices), looks each voxel
// up in the table that bank A holds as two 16-bit words an entry (high half
// a, R at address 2v; low half G, B at 2v + 1), shades the entry
// (docs/DATAPATH.md "The shaded sample"), feeds the datapath one sample
// every two clocks, and at the end of each ray of `ray_len_i` samples hands
// the four accumulators to the pixel writer and clears the datapath.
//
// Timing: the SRAM pins come from registers, so the word addressed in one
// clock is on the data pins during that clock and is taken at its end. A
// sample is HI (address 2v, and the reflectance entry of its direction in
// bank B) then LO (address 2v + 1, the datapath takes the shaded entry).
// The shading stage is split over the two: in HI a' and R' from the high
// half, in LO G' and B' from the low half with the (Fd, Fs) HI kept, so the
// datapath sees the shaded entry at the clock it saw the plain one and an
// unshaded render runs clock for clock as before (Fd = 128, Fs = 0 and
// Fg = 128 give X' = X and a' = a in either rounding). The clear after a
// ray's last sample shares its clock with the next sample's HI, so rays
// follow without a gap unless the pixel writer is still busy with the
// previous pixel.
//
// MIP and MinIP (mode_i): the samples only update m, the ray's largest
// (smallest) value; after its last one the sequencer looks m up (MHI, MLO)
// and composites that one entry on the cleared datapath; the pixel writer
// gets m beside the accumulators. Shading does not apply.
module vrc_imp_stream #(
  parameter int AccWidth = 12
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic                start_i,      // host START: counters to zero
  input  logic [16:0]         ray_len_i,    // samples per ray, >= 1
  input  logic                round_i,      // 0: trunc, 1: nearest
  input  logic                reflect_i,    // shaded samples read the reflectance map
  input  logic                gopac_i,      // shaded samples read the gradient-opacity table
  input  logic [1:0]          mode_i,       // vrc_pkg::IMP_MODE_*
  input  logic [15:0]         refl_zero_i,  // reflectance entry 16384 (a zero gradient)
  // Voxel FIFO: {shaded, ...} (vrc_imp_bus_if has the layout).
  input  logic [39:0]         fifo_rdata_i,
  input  logic                fifo_empty_i,
  output logic                fifo_pop_o,
  // Bank A (the table).
  output logic                lut_req_o,
  output logic [16:0]         lut_addr_o,
  input  logic [15:0]         lut_dq_i,
  // Bank B (the reflectance map, entries 0..16383).
  output logic                refl_req_o,
  output logic [13:0]         refl_addr_o,
  input  logic [15:0]         refl_dq_i,
  // The gradient-opacity table (vrc_imp_gtable).
  output logic                fg_re_o,
  output logic [7:0]          fg_raddr_o,
  input  logic [7:0]          fg_i,
  // Datapath.
  output logic                dp_en_o,
  output logic [31:0]         dp_entry_o,
  output logic                dp_clear_o,   // a ray is captured: clear
  input  logic [AccWidth-1:0] acc_a_i,
  input  logic [AccWidth-1:0] acc_r_i,
  input  logic [AccWidth-1:0] acc_g_i,
  input  logic [AccWidth-1:0] acc_b_i,
  // Pixel writer: one strobe a finished ray, words R, G, B, A of 16 bits,
  // and m (MIP/MinIP).
  input  logic                pix_busy_i,
  output logic                pix_we_o,
  output logic [63:0]         pix_data_o,
  output logic [15:0]         pix_m_o,
  // Status.
  output logic                busy_o,
  output logic [31:0]         count_o       // samples since START
`ifdef VRC_FAULT
  ,
  // Simulation only: XORed into {a', R'} and {Fd, Fs} as the HI clock
  // loads them (the shading stage's registers), and into m as a sample
  // updates it (the MIP / MinIP register); high when this clock's edge
  // loads the stage's registers for a sample (its HI) and when it takes a
  // sample (composites it, or updates m), so that a board counts samples.
  input  logic [31:0]         fault_shade_xor_i,
  input  logic [15:0]         fault_m_xor_i,
  output logic                fault_hi_o,
  output logic                fault_take_o
`endif
);
  typedef enum logic [2:0] {
    PhIdle = 3'd0,
    PhHi   = 3'd1,
    PhLo   = 3'd2,
    PhMHi  = 3'd3,  // MIP: m's high word
    PhMLo  = 3'd4   // MIP: m's low word, composited
  } phase_e;

  localparam logic [15:0] REFL_ONE = 16'h8000;  // Fd = 128, Fs = 0

  phase_e      phase_d, phase_q;
  logic [15:0] voxel_q, hi_q, refl_q;
  logic [14:0] dir_q;
  logic        shaded_q;
  logic [39:0] cur_q;
  logic        cur_valid_q, cur_half_q;
  logic [16:0] ray_cnt_q;
  logic        end_q;
  logic [31:0] count_q;
  logic [15:0] m_q;
  logic        m_first_q;

  logic        composite, mip, cur_shaded, last_half, advance, refill, capture;
  logic        lo_take, last, ray_done, fin_start, hi_phase;
  logic        use_refl, use_fg, m_take;
  logic [15:0] next_voxel, refl_cur, hi_d, refl_d;
  logic [7:0]  fg_eff, alpha_s, red_s, green_s, blue_s;

  assign composite  = (mode_i == vrc_pkg::IMP_MODE_COMPOSITE);
  assign mip        = (mode_i == vrc_pkg::IMP_MODE_MIP);
  assign cur_shaded = cur_q[39];
  assign next_voxel = cur_half_q ? cur_q[31:16] : cur_q[15:0];
  assign last_half  = cur_shaded || cur_q[32] || cur_half_q;
  assign lo_take    = (phase_q == PhLo) && !end_q;
  assign last       = (ray_cnt_q == ray_len_i - 17'd1);
  assign fin_start  = lo_take && last && !composite;
  assign ray_done   = (lo_take && last && composite) || (phase_q == PhMLo);
  assign advance    = cur_valid_q &&
                      (phase_q == PhIdle || (lo_take && !fin_start) || phase_q == PhMLo);
  assign refill     = (advance && last_half) || !cur_valid_q;
  assign fifo_pop_o = refill && !fifo_empty_i;
  assign capture    = end_q && !pix_busy_i;
  assign hi_phase   = (phase_q == PhHi) || (phase_q == PhMHi);

  always_comb begin
    phase_d = phase_q;
    case (phase_q)
      PhIdle:  if (advance) phase_d = PhHi;
      PhHi:    phase_d = PhLo;
      PhLo: begin
        if (fin_start) begin
          phase_d = PhMHi;
        end else if (lo_take && advance) begin
          phase_d = PhHi;
        end else if (lo_take) begin
          phase_d = PhIdle;
        end
      end
      PhMHi:   phase_d = PhMLo;
      PhMLo: begin
        if (advance) begin
          phase_d = PhHi;
        end else begin
          phase_d = PhIdle;
        end
      end
      default: phase_d = PhIdle;
    endcase
  end

  // The shading stage. A sample sent plain, or any sample in MIP/MinIP (and
  // m's lookup), gets the identity factors.
  assign use_refl    = reflect_i && shaded_q && composite && (phase_q == PhHi);
  assign use_fg      = gopac_i && shaded_q && composite;
  assign refl_req_o  = use_refl && !dir_q[14];
  assign refl_addr_o = dir_q[13:0];
  assign refl_cur    = !use_refl ? REFL_ONE : (dir_q[14] ? refl_zero_i : refl_dq_i);
  assign fg_eff      = use_fg ? fg_i : 8'd128;
  assign fg_re_o     = advance;
  assign fg_raddr_o  = cur_q[38:31];

  vrc_shade_opacity u_shade_a (
    .alpha_i(lut_dq_i[15:8]),
    .fg_i   (fg_eff),
    .round_i(round_i),
    .alpha_o(alpha_s)
  );

  vrc_shade_color u_shade_r (
    .color_i(lut_dq_i[7:0]),
    .fd_i   (refl_cur[15:8]),
    .fs_i   (refl_cur[7:0]),
    .round_i(round_i),
    .color_o(red_s)
  );

  vrc_shade_color u_shade_g (
    .color_i(lut_dq_i[15:8]),
    .fd_i   (refl_q[15:8]),
    .fs_i   (refl_q[7:0]),
    .round_i(round_i),
    .color_o(green_s)
  );

  vrc_shade_color u_shade_b (
    .color_i(lut_dq_i[7:0]),
    .fd_i   (refl_q[15:8]),
    .fs_i   (refl_q[7:0]),
    .round_i(round_i),
    .color_o(blue_s)
  );

`ifdef VRC_FAULT
  assign hi_d   = {alpha_s, red_s} ^ fault_shade_xor_i[31:16];
  assign refl_d = refl_cur ^ fault_shade_xor_i[15:0];
`else
  assign hi_d   = {alpha_s, red_s};
  assign refl_d = refl_cur;
`endif

  // m: the ray's first sample, then the larger (MIP) or smaller (MinIP).
  assign m_take = m_first_q || (mip ? (voxel_q > m_q) : (voxel_q < m_q));

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      phase_q     <= PhIdle;
      voxel_q     <= '0;
      dir_q       <= '0;
      shaded_q    <= 1'b0;
      hi_q        <= '0;
      refl_q      <= REFL_ONE;
      cur_q       <= '0;
      cur_valid_q <= 1'b0;
      cur_half_q  <= 1'b0;
      ray_cnt_q   <= '0;
      end_q       <= 1'b0;
      count_q     <= '0;
      m_q         <= '0;
      m_first_q   <= 1'b1;
    end else begin
      phase_q <= phase_d;
`ifdef VRC_ASSERT
      assert (!(ray_done && end_q)) else $error("vrc_imp_stream: a ray ended before the last was captured");
`endif
      if (advance) begin
        voxel_q  <= next_voxel;
        dir_q    <= cur_shaded ? cur_q[30:16] : 15'd0;
        shaded_q <= cur_shaded;
      end
      if (hi_phase) begin
        hi_q   <= hi_d;
        refl_q <= refl_d;
      end
      if (fifo_pop_o) begin
        cur_q       <= fifo_rdata_i;
        cur_half_q  <= 1'b0;
        cur_valid_q <= 1'b1;
      end else if (advance && last_half) begin
        cur_valid_q <= 1'b0;
      end else if (advance) begin
        cur_half_q <= 1'b1;
      end
      if (start_i) begin
        ray_cnt_q <= '0;
        end_q     <= 1'b0;
        count_q   <= '0;
        m_first_q <= 1'b1;
      end else begin
        if (lo_take) begin
          count_q   <= count_q + 32'd1;
          m_first_q <= last;
`ifdef VRC_FAULT
          m_q <= (m_take ? voxel_q : m_q) ^ fault_m_xor_i;
`else
          if (m_take) m_q <= voxel_q;
`endif
          ray_cnt_q <= last ? 17'd0 : ray_cnt_q + 17'd1;
        end
        if (ray_done) begin
          end_q <= 1'b1;
        end else if (capture) begin
          end_q <= 1'b0;
        end
      end
    end
  end

  assign lut_req_o  = (phase_q != PhIdle);
  assign lut_addr_o = {(phase_q == PhMHi || phase_q == PhMLo) ? m_q : voxel_q,
                       phase_q == PhLo || phase_q == PhMLo};
  assign dp_en_o    = (lo_take && composite) || (phase_q == PhMLo);
  assign dp_entry_o = {hi_q, green_s, blue_s};
  assign dp_clear_o = capture;
  assign pix_we_o   = capture;
  assign pix_data_o = {16'(acc_r_i), 16'(acc_g_i), 16'(acc_b_i), 16'(acc_a_i)};
  assign pix_m_o    = m_q;
  assign busy_o     = cur_valid_q || !fifo_empty_i || (phase_q != PhIdle) || end_q ||
                      pix_busy_i;
  assign count_o    = count_q;
`ifdef VRC_FAULT
  assign fault_hi_o   = (phase_q == PhHi);
  assign fault_take_o = lo_take;
`endif
endmodule : vrc_imp_stream
