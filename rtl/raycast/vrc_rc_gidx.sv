// SPDX-License-Identifier: MIT
// A sample's gradient G to its two table addresses (docs/DATAPATH.md
// "The direction index" and "The magnitude index"):
//
//   L = |Gx| + |Gy| + |Gz|; L = 0: dir = 16384; else X, Y = Gx, Gy (Gz >= 0)
//   or sgn(Gx) (L - |Gy|), sgn(Gy) (L - |Gx|) (Gz < 0, sgn(0) = +1);
//   i = min(((X + L) 64) div L, 127), j likewise, dir = 128 j + i;
//   mag = min(isqrt(Gx^2 + Gy^2 + Gz^2) >> (bits - 8), 255).
//
// Division-free in the sense of the hardware: both quotients are at most
// 128 (X + L <= 2L), so eight restoring steps give them, one a stage; the
// square root is the digit-by-digit (restoring) isqrt, one result bit a
// stage. Stage 0 takes |G|, L, the fold and the squares; stages 1 .. Root
// the square root's bits (the first eight also the quotients' bits); the
// last stage the clamps and the index. Latency Root + 2 clocks (20 for
// 16-bit data); one sample a clock; the pipeline stalls as a whole while
// valid_o is held against !ready_i. bits_i (8 .. VoxWidth, the data's r)
// is held for a frame.
module vrc_rc_gidx #(
  parameter int GW       = 17,  // gradient component width, signed
  parameter int TagWidth = 1
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic [4:0]          bits_i,
  input  logic                valid_i,
  output logic                ready_o,
  input  logic [3*GW-1:0]     grad_i,  // x at [0 +: GW], y, z above
  input  logic [TagWidth-1:0] tag_i,
  output logic                valid_o,
  input  logic                ready_i,
  output logic [14:0]         dir_o,
  output logic [7:0]          mag_o,
  output logic [3*GW-1:0]     grad_o,
  output logic [TagWidth-1:0] tag_o
);
  localparam int LW   = GW + 2;          // L <= 3 (2^(GW-1))
  localparam int NW   = LW + 7;          // (X + L) 64 <= 128 L
  localparam int SQW  = 2 * GW + 2;      // Gx^2 + Gy^2 + Gz^2, even
  localparam int Root = SQW / 2;         // result bits of the isqrt
  localparam int S    = Root + 1;        // stages 0 .. Root

  logic en;
  assign en      = !valid_o || ready_i;
  assign ready_o = en;

  // Stage 0: |G|, L, the fold, the squares; a function, computed under the
  // stage's load (as the steps below), so that an idle pipeline costs the
  // simulation nothing. {L, X + L, Y + L, |G|^2} out.
  localparam int S0W = LW + 2 * (LW + 1) + SQW;
  function automatic logic [S0W-1:0] stage0(input logic [3*GW-1:0] g);
    logic signed [GW-1:0] gx, gy, gz;
    logic [LW-1:0]        ax, ay, az, l;
    logic [LW-1:0]        gxe, gye, gze;  // sign-extended
    logic [LW:0]          xl, yl;
    logic [SQW-1:0]       sq;
    {gz, gy, gx} = g;
    gxe = {{(LW - GW){gx[GW-1]}}, gx};
    gye = {{(LW - GW){gy[GW-1]}}, gy};
    gze = {{(LW - GW){gz[GW-1]}}, gz};
    ax = gx[GW-1] ? -gxe : gxe;
    ay = gy[GW-1] ? -gye : gye;
    az = gz[GW-1] ? -gze : gze;
    l  = ax + ay + az;
    // X + L and Y + L, 0 .. 2L: Gz >= 0: G + L; Gz < 0: sgn(G) = +1 gives
    // 2L - |other|, sgn(G) = -1 gives |other|.
    xl = !gz[GW-1] ? {gxe[LW-1], gxe} + {1'b0, l}
       : gx[GW-1]  ? {1'b0, ay} : {l, 1'b0} - {1'b0, ay};
    yl = !gz[GW-1] ? {gye[LW-1], gye} + {1'b0, l}
       : gy[GW-1]  ? {1'b0, ax} : {l, 1'b0} - {1'b0, ax};
    sq = SQW'(gx * gx) + SQW'(gy * gy) + SQW'(gz * gz);
    stage0 = {l, xl, yl, sq};
  endfunction

  // Pipeline state: an unpacked array each, one element a stage. A stage's
  // registers are loaded only when the stage before holds a sample: a
  // bubble leaves them as they were, so an empty pipeline (an unshaded
  // frame) costs the simulation nothing but the valid bits (a packed vector
  // of all stages cost Verilator's model a masked wide slice a field a
  // clock). What a
  // stage holds under a clear valid bit is never read (valid_o qualifies
  // every output). mem2reg: Yosys keeps them as the registers they are.
  localparam int GT = 3 * GW;
  logic [S-1:0]          valid_q;
  (* mem2reg *) logic [LW-1:0]         l_q    [S];
  (* mem2reg *) logic [NW-1:0]         rx_q   [S];   // the quotients' remainders
  (* mem2reg *) logic [NW-1:0]         ry_q   [S];
  (* mem2reg *) logic [7:0]            qx_q   [S];
  (* mem2reg *) logic [7:0]            qy_q   [S];
  (* mem2reg *) logic [SQW-1:0]        op_q   [S];   // the isqrt's remainder and partial root
  (* mem2reg *) logic [SQW-1:0]        res_q  [S];
  (* mem2reg *) logic [GT-1:0]         grad_q [S];
  (* mem2reg *) logic [TagWidth-1:0]   tag_q  [S];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid_q <= '0;
    end else if (en) begin
      valid_q <= {valid_q[S-2:0], valid_i};
    end
  end

  always_ff @(posedge clk_i) begin
    if (en && valid_i) begin
      logic [LW-1:0]  l;
      logic [LW:0]    xl, yl;
      logic [SQW-1:0] sq;
      {l, xl, yl, sq} = stage0(grad_i);
      l_q[0]    <= l;
      rx_q[0]   <= {xl, 6'b0};
      ry_q[0]   <= {yl, 6'b0};
      qx_q[0]   <= '0;
      qy_q[0]   <= '0;
      op_q[0]   <= sq;
      res_q[0]  <= '0;
      grad_q[0] <= grad_i;
      tag_q[0]  <= tag_i;
    end
  end

  // A stage's two steps, functions so that they are computed under the
  // stage's load (a Verilator model computes an assign every clock; these
  // only when the stage takes a sample). The isqrt's step for result bit
  // Root - s: one = 4^(Root - s); {remainder, partial root} out.
  function automatic logic [2*SQW-1:0] root_step(input logic [SQW-1:0] op,
                                                 input logic [SQW-1:0] res,
                                                 input logic [SQW-1:0] one);
    logic [SQW-1:0] trial;
    logic           take;
    trial = res + one;
    take  = op >= trial;
    root_step = take ? {op - trial, (res >> 1) + one} : {op, res >> 1};
  endfunction
  // A quotient's restoring step for bit b = 8 - s (stages 1 .. 8; the
  // stages after keep it): dx = L << b; {remainder, quotient} out.
  function automatic logic [NW+7:0] div_step(input logic [NW-1:0] r, input logic [7:0] q,
                                             input logic [NW-1:0] dx, input logic [7:0] bit_b);
    logic t;
    t = r >= dx;
    div_step = t ? {r - dx, q | bit_b} : {r, q};
  endfunction

  for (genvar s = 1; s < S; s++) begin : g_stage
    localparam logic [SQW-1:0] One = SQW'(1) << (2 * (Root - s));
    always_ff @(posedge clk_i) begin
      if (en && valid_q[s-1]) begin
        l_q[s]               <= l_q[s-1];
        {op_q[s], res_q[s]}  <= root_step(op_q[s-1], res_q[s-1], One);
        if (s <= 8) begin
          {rx_q[s], qx_q[s]} <= div_step(rx_q[s-1], qx_q[s-1], NW'(l_q[s-1]) << (8 - s),
                                         8'd1 << (8 - s));
          {ry_q[s], qy_q[s]} <= div_step(ry_q[s-1], qy_q[s-1], NW'(l_q[s-1]) << (8 - s),
                                         8'd1 << (8 - s));
        end else begin
          {rx_q[s], qx_q[s]} <= {rx_q[s-1], qx_q[s-1]};
          {ry_q[s], qy_q[s]} <= {ry_q[s-1], qy_q[s-1]};
        end
        grad_q[s] <= grad_q[s-1];
        tag_q[s]  <= tag_q[s-1];
      end
    end
  end

  // The last stage: clamps, the index, the magnitude's shift; a function
  // under the last stage's load, as stage 0. {dir, mag} out.
  function automatic logic [22:0] last_stage(input logic [7:0] qx_last, input logic [7:0] qy_last,
                                             input logic [SQW-1:0] root, input logic [LW-1:0] l_last,
                                             input logic [4:0] bits);
    logic [6:0]     ci, cj;
    logic [SQW-1:0] shifted;
    logic [14:0]    dir;
    logic [7:0]     mag;
    ci      = qx_last[7] ? 7'd127 : qx_last[6:0];
    cj      = qy_last[7] ? 7'd127 : qy_last[6:0];
    shifted = root >> (bits - 5'd8);
    dir     = (l_last == '0) ? 15'd16384 : {1'b0, cj, ci};
    mag     = (shifted > SQW'(255)) ? 8'd255 : shifted[7:0];
    last_stage = {dir, mag};
  endfunction

  logic                valid_out_q;
  logic [14:0]         dir_q;
  logic [7:0]          mag_q;
  logic [3*GW-1:0]     grad_out_q;
  logic [TagWidth-1:0] tag_out_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid_out_q <= 1'b0;
    else if (en) valid_out_q <= valid_q[S-1];
  end
  always_ff @(posedge clk_i) begin
    if (en && valid_q[S-1]) begin
      {dir_q, mag_q} <= last_stage(qx_q[S-1], qy_q[S-1], res_q[S-1], l_q[S-1], bits_i);
      grad_out_q     <= grad_q[S-1];
      tag_out_q      <= tag_q[S-1];
    end
  end

  assign valid_o = valid_out_q;
  assign dir_o   = dir_q;
  assign mag_o   = mag_q;
  assign grad_o  = grad_out_q;
  assign tag_o   = tag_out_q;

  // The remainders end unused (only the quotients and the root are wanted).
  logic [2*NW+SQW-1:0] unused_rem;
  assign unused_rem = {rx_q[S-1], ry_q[S-1], op_q[S-1]};
endmodule : vrc_rc_gidx
