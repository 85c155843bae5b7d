// SPDX-License-Identifier: MIT
// The ray generator (docs/DATAPATH.md "Any view direction"): from the basis
// U, V, D (nine Q16 integers) and the view's image and sample range, every
// pixel (i, j), row by row (j outer, i inner), and along its ray every
// sample k = k_lo .. k_hi, each as one beat:
//
//   P = (u_lo + i) U + (v_lo + j) V + k D              (exact, PosW bits)
//   inside: lo 65536 <= P_axis <= hi 65536 on every axis (the box's lo, hi)
//   cell = P >> 16, frac = (P >> 8) & 255, last = (cell == N - 1)
//
// as host/core/view.h's ViewGeometry::Point and Inside give them, and the
// interpolator's corners and weights (docs/DATAPATH.md "The trilinear
// value"). The positions are stepped, not multiplied: P += D a sample,
// the pixel's base += U a pixel, the row's += V a row. Three multipliers
// (a scalar times D, U or V) serve the frame's start (u_lo U, v_lo V,
// k_lo D: three clocks after start_i) and a skip.
//
// Skipping (empty-space skipping, or a ray started at sample k): when a beat
// is accepted with skip_i high and it is not its ray's last, the ray's next
// beat is sample skip_k_i, P = base + skip_k_i D, one clock later (one
// bubble). A sample past k_hi is a beat with inside_o low and ray_end_o
// high: every ray ends with exactly one ray_end_o beat; ray_start_o marks
// its first. Beats that are not inside are no samples (the contract's
// "does not exist"): the consumer drops them.
//
// Leaping (empty-space skipping over a block, docs/RAYCAST.md "Leaping
// over empty blocks"): when a beat is accepted with leap_i high (and skip_i
// low) and it is not its ray's last, the ray's next beat is the first sample
// past the beat's block of 8^3 voxels (P >> 19 per axis), at most
// LeapMax + 1 samples on, with no bubble. Per axis a, the samples k + t that
// stay in the block are t = 0 .. floor(room_a / |D_a|), room_a the Q16
// distance to the block's last coordinate that way; a 4-bit restoring
// division (four compare-subtracts of |D_a| << 3 .. |D_a| << 0, after a test
// against 16 |D_a|) gives that count exactly up to LeapMax = 15, and the
// smallest over the axes, c, is the leap: k + c + 1, P + (c + 1) D. Every
// sample passed over lies in the beat's block (the block is convex), so a
// consumer that leaps only from a block it would skip drops exactly the
// samples it would have dropped one by one.
//
// Throughput one beat a clock (after a skip, one bubble); the beat's fields
// are registers, inside_o and the cell are combinational from them.
//
// Strips (parameter Strips = 1): the pixels in strips of 2^StripLog2
// columns instead, left to right, each strip from its top row to its
// bottom, in each row the strip's pixels left to right (the last strip as
// wide as the image leaves it). The same beats in another order: the rays
// a brick's reach spans follow closer on one another, so the voxel cache
// reads each brick fewer times (docs/RAYCAST.md "Measured").
module vrc_rc_raygen #(
  parameter int PosW      = 40,   // Q16 position, signed
  parameter int CoordW    = 20,   // u_lo, v_lo, k, signed
  parameter bit Strips    = 1'b0,
  parameter int StripLog2 = 1     // strips of 2^StripLog2 columns (>= 1)
) (
  input  logic                     clk_i,
  input  logic                     rst_ni,
  // The frame's registers, held while busy_o.
  input  logic [53:0]              u_i,          // Ux at [0 +: 18], Uy, Uz, signed
  input  logic [53:0]              v_i,
  input  logic [53:0]              d_i,
  input  logic [CoordW-1:0]        u_lo_i,       // signed
  input  logic [CoordW-1:0]        v_lo_i,
  input  logic [CoordW-1:0]        k_lo_i,
  input  logic [CoordW-1:0]        k_hi_i,
  input  logic [14:0]              width_i,      // W, 1 .. 16384
  input  logic [14:0]              height_i,     // H
  input  logic [47:0]              box_lo_i,     // lo per axis (x at [0 +: 16])
  input  logic [47:0]              box_hi_i,     // hi (inclusive: x1 - 1)
  input  logic [47:0]              dim_last_i,   // N - 1 per axis
  input  logic                     start_i,
  output logic                     busy_o,
  output logic                     done_o,       // one clock, after the last beat
  // Skipping, with an accepted beat.
  input  logic                     skip_i,
  input  logic [CoordW-1:0]        skip_k_i,     // signed
  input  logic                     leap_i,       // past the beat's block (skip_i low)
  // The beats.
  output logic                     valid_o,
  input  logic                     ready_i,
  output logic [14:0]              pix_i_o,
  output logic [14:0]              pix_j_o,
  output logic [CoordW-1:0]        k_o,
  output logic [3*PosW-1:0]        pos_o,        // P_x at [0 +: PosW]
  output logic                     inside_o,
  output logic [47:0]              cell_o,       // x0 at [0 +: 16], y0, z0
  output logic [23:0]              frac_o,       // fx at [0 +: 8], fy, fz
  output logic [2:0]               last_o,       // cell == N - 1, per axis
  output logic                     ray_start_o,
  output logic                     ray_end_o,
  output logic                     frame_end_o   // the frame's last beat
);
  typedef enum logic [2:0] {
    StIdle, StInitU, StInitV, StInitD, StRun, StSkip
  } state_e;
  state_e state_q;

  logic [3*PosW-1:0]   row_q, base_q, kd0_q, pos_q, strip_q;
  logic [14:0]         i0_q;   // the strip's first column (0 in row order)
  logic [CoordW-1:0]   k_q, skip_k_q;
  logic [14:0]         i_q, j_q;
  logic                first_q, done_q;

  // The multipliers: scalar times a basis vector, per axis.
  logic signed [CoordW-1:0] mul_s;
  logic        [53:0]       mul_v;
  always_comb begin
    case (state_q)
      StInitU: begin mul_s = $signed(u_lo_i);   mul_v = u_i; end
      StInitV: begin mul_s = $signed(v_lo_i);   mul_v = v_i; end
      StSkip:  begin mul_s = $signed(skip_k_q); mul_v = d_i; end
      default: begin mul_s = $signed(k_lo_i);   mul_v = d_i; end
    endcase
  end
  logic [3*PosW-1:0] prod;
  for (genvar a = 0; a < 3; a++) begin : g_mul
    logic signed [PosW-1:0] p;
    assign p = PosW'(mul_s) * PosW'($signed(mul_v[18*a +: 18]));
    assign prod[a*PosW +: PosW] = p;
  end

  // Per-axis sums of two position vectors.
  function automatic logic [3*PosW-1:0] vadd(input logic [3*PosW-1:0] x,
                                                 input logic [3*PosW-1:0] y);
    logic [3*PosW-1:0] r;
    for (int a = 0; a < 3; a++) r[a*PosW +: PosW] = x[a*PosW +: PosW] + y[a*PosW +: PosW];
    vadd = r;
  endfunction
  function automatic logic [3*PosW-1:0] vext_strip(input logic [53:0] q);
    logic [3*PosW-1:0] r;
    for (int a = 0; a < 3; a++) begin
      r[a*PosW +: PosW] = PosW'($signed(q[18*a +: 18])) <<< StripLog2;
    end
    vext_strip = r;
  endfunction
  function automatic logic [3*PosW-1:0] vext(input logic [53:0] q);
    logic [3*PosW-1:0] r;
    for (int a = 0; a < 3; a++) r[a*PosW +: PosW] = PosW'($signed(q[18*a +: 18]));
    vext = r;
  endfunction

  // row_end: the pixel ends its row (or its strip's row); last_pix: the
  // frame's last pixel.
  logic last_k, last_i, last_j, accept, row_end, last_strip, last_pix;
  assign last_k = $signed(k_q) >= $signed(k_hi_i);
  assign last_i = i_q == width_i - 15'd1;
  assign last_j = j_q == height_i - 15'd1;
  assign accept = state_q == StRun && ready_i;
  assign row_end    = last_i || (Strips && &i_q[StripLog2-1:0]);
  assign last_strip = !Strips || (i_q >> StripLog2) == ((width_i - 15'd1) >> StripLog2);
  assign last_pix   = row_end && last_j && last_strip;

  logic [3*PosW-1:0] next_row, next_base, next_strip;
  assign next_row   = vadd(row_q, vext(v_i));
  // In row order the strip registers are never read (no logic for them).
  assign next_strip = Strips ? vadd(strip_q, vext_strip(u_i)) : next_row;
  assign next_base  = !row_end ? vadd(base_q, vext(u_i)) : !last_j ? next_row : next_strip;

  // The leap: c = the samples after this beat still in its block, at most
  // LeapMax (15), the smallest over the axes; the next beat is k + c + 1.
  function automatic logic [3:0] block_steps(input logic [18:0] off, input logic [17:0] da);
    logic [22:0] mag, room, r;
    logic [17:0] neg;
    logic [3:0]  q;
    neg  = ~da + 18'd1;                    // |D_a| of a negative D_a (2^17 too)
    mag  = {5'd0, da[17] ? neg : da};
    room = {4'd0, da[17] ? off : ~off};
    // (Always divided, then capped: no loop variable left unassigned.)
    r = room;
    for (int b = 3; b >= 0; b--) begin
      if (r >= (mag << b)) begin
        r = r - (mag << b);
        q[b] = 1'b1;
      end else begin
        q[b] = 1'b0;
      end
    end
    if (mag == '0 || room >= (mag << 4)) q = 4'd15;
    block_steps = q;
  endfunction
  // (c + 1) D per axis, as shifted copies of D.
  function automatic logic [PosW-1:0] times_d(input logic [4:0] n,
                                              input logic signed [17:0] da);
    logic [PosW-1:0] acc;
    acc = '0;
    for (int b = 0; b < 5; b++) begin
      if (n[b]) acc = acc + (PosW'(da) << b);
    end
    times_d = acc;
  endfunction
  logic [11:0]       leap_s;   // each axis's count, x low
  logic [3:0]        leap_c;
  logic [4:0]        leap_n;   // c + 1: 1 .. 16
  logic [3*PosW-1:0] leap_d;
  for (genvar a = 0; a < 3; a++) begin : g_leap
    assign leap_s[4*a +: 4] = block_steps(pos_q[a*PosW +: 19], d_i[18*a +: 18]);
    assign leap_d[a*PosW +: PosW] = times_d(leap_n, $signed(d_i[18*a +: 18]));
  end
  logic [3:0] leap_xy;
  assign leap_xy = leap_s[7:4] < leap_s[3:0] ? leap_s[7:4] : leap_s[3:0];
  assign leap_c  = leap_s[11:8] < leap_xy ? leap_s[11:8] : leap_xy;
  assign leap_n = {1'b0, leap_c} + 5'd1;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q <= StIdle;
      done_q  <= 1'b0;
    end else begin
      done_q <= 1'b0;
      case (state_q)
        StIdle:  if (start_i) state_q <= StInitU;
        StInitU: state_q <= StInitV;
        StInitV: state_q <= StInitD;
        StInitD: state_q <= StRun;
        StSkip:  state_q <= StRun;
        StRun: begin
          if (accept) begin
            if (last_k && last_pix) begin
              state_q <= StIdle;
              done_q  <= 1'b1;
            end else if (!last_k && skip_i) begin
              state_q <= StSkip;
            end
          end
        end
        default: state_q <= StIdle;
      endcase
    end
  end

  always_ff @(posedge clk_i) begin
    case (state_q)
      StInitU: row_q <= prod;
      StInitV: row_q <= vadd(row_q, prod);
      StInitD: begin
        kd0_q   <= prod;
        base_q  <= row_q;
        strip_q <= row_q;
        i0_q    <= '0;
        pos_q   <= vadd(row_q, prod);
        k_q     <= k_lo_i;
        i_q     <= '0;
        j_q     <= '0;
        first_q <= 1'b1;
      end
      StSkip: begin
        pos_q <= vadd(base_q, prod);
        k_q   <= skip_k_q;
      end
      StRun: begin
        if (accept) begin
          if (last_k) begin
            // The next pixel.
            if (!row_end) begin
              i_q <= i_q + 15'd1;
            end else if (!last_j) begin
              row_q <= next_row;
              i_q   <= Strips ? i0_q : 15'd0;
              j_q   <= j_q + 15'd1;
            end else begin
              // The next strip (in row order: the frame's end, no matter).
              strip_q <= next_strip;
              row_q   <= next_strip;
              i0_q    <= i0_q + (15'd1 << StripLog2);
              i_q     <= i0_q + (15'd1 << StripLog2);
              j_q     <= '0;
            end
            base_q  <= next_base;
            pos_q   <= vadd(next_base, kd0_q);
            k_q     <= k_lo_i;
            first_q <= 1'b1;
          end else begin
            first_q <= 1'b0;
            if (skip_i) begin
              skip_k_q <= skip_k_i;
            end else if (leap_i) begin
              pos_q <= vadd(pos_q, leap_d);
              k_q   <= k_q + CoordW'(leap_n);
            end else begin
              pos_q <= vadd(pos_q, vext(d_i));
              k_q   <= k_q + CoordW'(1);
            end
          end
        end
      end
      default: ;
    endcase
  end

  // The beat's combinational fields.
  logic [2:0] in_axis;
  for (genvar a = 0; a < 3; a++) begin : g_axis
    logic signed [PosW-1:0] p, lo_q16, hi_q16;
    assign p      = pos_q[a*PosW +: PosW];
    assign lo_q16 = {{(PosW - 32){1'b0}}, box_lo_i[16*a +: 16], 16'b0};
    assign hi_q16 = {{(PosW - 32){1'b0}}, box_hi_i[16*a +: 16], 16'b0};
    assign in_axis[a] = p >= lo_q16 && p <= hi_q16;
    assign cell_o[16*a +: 16] = p[31:16];
    assign frac_o[8*a +: 8]   = p[15:8];
    assign last_o[a] = p[31:16] == dim_last_i[16*a +: 16];
  end

  assign busy_o      = state_q != StIdle;
  assign done_o      = done_q;
  assign valid_o     = state_q == StRun;
  assign pix_i_o     = i_q;
  assign pix_j_o     = j_q;
  assign k_o         = k_q;
  assign pos_o       = pos_q;
  assign inside_o    = (&in_axis) && $signed(k_q) <= $signed(k_hi_i);
  assign ray_start_o = first_q;
  assign ray_end_o   = last_k;
  assign frame_end_o = last_k && last_pix;
endmodule : vrc_rc_raygen
