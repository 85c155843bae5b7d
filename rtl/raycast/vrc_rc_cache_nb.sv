// SPDX-License-Identifier: MIT
// The ray-casting core's voxel cache, non-blocking (docs/RAYCAST.md "The
// cache"): vrc_rc_cache's layout, lines, banks, tag parts, ports and
// counters, but a miss no longer stops the look-ups. The tags are written
// when a cell is looked up, its missing bricks are requested at once, and
// the cell waits in a queue of up to Cells cells until every burst
// requested before it has returned; the cells behind it go on being looked
// up and their misses requested meanwhile (misses under misses, hits under
// misses). The cells still leave in the order they came in.
//
// Same answers, same counters: the look-ups happen in the cells' order and
// each writes the tags of its missing bricks, so every cell sees the tags
// vrc_rc_cache would show it, and hits, misses and bursts are the same.
//
// A line held by a queued cell is never refilled under it: each tag part
// keeps, per line, how many cells in the queue (or at the output) use it,
// and a cell whose missing brick would evict a line in use waits at the
// look-up until that count is 0. The banks are read when the cell leaves
// the queue, one clock before its corners are shown; the corners stay
// while the output is held.
//
// Clocks: a hit one a clock; a miss of m bricks m + 1 clocks at the
// look-up (the tag write, then a request a clock), after which the next
// cell is looked up while the bursts are on their way.
module vrc_rc_cache_nb #(
  parameter int CoordWidth   = 9,   // voxel coordinates 0 .. 2^CoordWidth - 1
  parameter int LX           = 3,   // log2 of the lines along each axis (>= 2)
  parameter int LY           = 3,
  parameter int LZ           = 3,
  parameter int PayloadWidth = 24,
  parameter int LogCells     = 4    // log2 of the queue's cells
) (
  input  logic                    clk_i,
  input  logic                    rst_ni,
  input  logic [CoordWidth:0]     cfg_nx_i,
  input  logic [CoordWidth:0]     cfg_ny_i,
  input  logic [CoordWidth:0]     cfg_nz_i,
  input  logic [23:0]             cfg_base_i,
  // Invalidate every line: taken when no cell is in the cache.
  input  logic                    flush_i,
  input  logic                    in_valid_i,
  output logic                    in_ready_o,
  input  logic [CoordWidth-1:0]   in_x0_i,
  input  logic [CoordWidth-1:0]   in_y0_i,
  input  logic [CoordWidth-1:0]   in_z0_i,
  input  logic [PayloadWidth-1:0] in_payload_i,
  output logic                    out_valid_o,
  input  logic                    out_ready_i,
  output logic [127:0]            out_vox_o,
  output logic [PayloadWidth-1:0] out_payload_o,
  output logic                    req_valid_o,
  input  logic                    req_ready_i,
  output logic                    req_write_o,
  output logic [23:0]             req_addr_o,
  output logic [127:0]            req_wdata_o,
  output logic [3:0]              req_tag_o,
  input  logic                    rd_valid_i,
  input  logic [127:0]            rd_data_i,
  input  logic [3:0]              rd_tag_i,
  input  logic                    cnt_clear_i,
  output logic [31:0]             cnt_hits_o,
  output logic [31:0]             cnt_misses_o,
  output logic [31:0]             cnt_bursts_o,
  output logic                    err_o
);
  localparam int CW = CoordWidth;
  localparam int BW = CoordWidth - 1;        // brick coordinate bits
  localparam int SW = LX + LY + LZ;          // line index bits
  localparam int PW = SW - 3;                // index bits within a tag part
  localparam int TW = 1 + 3 * BW - SW;       // valid bit and the tag proper
  localparam int NC = 1 << LogCells;         // queued cells
  localparam int QW = 9;                     // burst sequence numbers
  localparam int RW = LogCells + 2;          // a line's users (queue + output)
  localparam int FW = 4;                     // bursts in flight: up to 2^FW - 1
  localparam int CellW = QW + 3 * CW + 3 + PayloadWidth;

  function automatic logic [BW-1:0] part_brick(input logic [BW-1:0] lo, input logic q);
    part_brick = (q == lo[0]) ? lo : lo + 1'b1;
  endfunction
  function automatic logic [BW-1:0] bank_brick(input logic [CW-1:0] c0, input logic p);
    bank_brick = (!p && c0[0]) ? c0[CW-1:1] + 1'b1 : c0[CW-1:1];
  endfunction
  function automatic logic part_needed(input logic [1:0] c0, input logic clamp,
                                       input logic q);
    part_needed = (q == c0[1]) || (c0[0] && !clamp);
  endfunction
  // Tag part q's line (PW bits) of the cell with floor (x0, y0, z0): the
  // floors' parities and the bricks' tag bits take no part.
  /* verilator lint_off UNUSEDSIGNAL */
  function automatic logic [PW-1:0] part_line(input logic [CW-1:0] x0, input logic [CW-1:0] y0,
                                              input logic [CW-1:0] z0, input logic [2:0] q);
    logic [BW-1:0] bx, by, bz;
    bx = part_brick(x0[CW-1:1], q[0]);
    by = part_brick(y0[CW-1:1], q[1]);
    bz = part_brick(z0[CW-1:1], q[2]);
    part_line = {bz[LZ-1:1], by[LY-1:1], bx[LX-1:1]};
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */
  // Which parts a cell uses (from its floors' two low bits).
  function automatic logic [7:0] parts_needed(input logic [1:0] x0, input logic [1:0] y0,
                                              input logic [1:0] z0, input logic [2:0] clamp);
    for (int q = 0; q < 8; q++) begin
      parts_needed[q] = part_needed(x0, clamp[0], q[0]) && part_needed(y0, clamp[1], q[1]) &&
                        part_needed(z0, clamp[2], q[2]);
    end
  endfunction

  typedef enum logic [1:0] {
    StFlush = 2'd0,
    StRun   = 2'd1
  } state_e;
  state_e state_q;

  // --- stage B: the look-up ------------------------------------------------
  logic                    b_valid_q, b_first_q, b_req_q;  // b_req_q: requesting
  logic [CW-1:0]           b_x0_q, b_y0_q, b_z0_q;
  logic [2:0]              b_clamp_q;
  logic [PayloadWidth-1:0] b_payload_q;

  logic          accept;
  logic [CW-1:0] n_x0, n_y0, n_z0;
  assign n_x0 = accept ? in_x0_i : b_x0_q;
  assign n_y0 = accept ? in_y0_i : b_y0_q;
  assign n_z0 = accept ? in_z0_i : b_z0_q;

  logic [8*TW-1:0] tag_rdata;
  logic [127:0]    bank_rdata;
  logic [7:0]      tag_we;
  logic [8*PW-1:0] tag_waddr;
  logic [8*TW-1:0] tag_wdata;
  logic            bank_we;
  logic [SW-1:0]   bank_waddr;
  logic [CW-1:0]   r_x0, r_y0, r_z0;   // the cell whose corners the banks read
  logic [PW-1:0]   flush_idx_q;

  logic [8*BW-1:0] pbx, pby, pbz;   // stage B's brick of part q at BW q
  logic [7:0]      needed, match, missing, conflict;
  logic            hit;
  logic [8*PW-1:0] b_line;          // stage B's line of part q at PW q

  for (genvar q = 0; q < 8; q++) begin : g_part
    logic [PW-1:0] raddr;
    assign raddr = part_line(n_x0, n_y0, n_z0, 3'(q));
    vrc_rc_cache_ram #(.Width(TW), .Depth(1 << PW)) u_tag (
      .clk_i, .we_i(tag_we[q]), .waddr_i(tag_waddr[PW*q +: PW]),
      .wdata_i(tag_wdata[TW*q +: TW]), .raddr_i(raddr), .rdata_o(tag_rdata[TW*q +: TW]));
    assign pbx[BW*q +: BW] = part_brick(b_x0_q[CW-1:1], q[0]);
    assign pby[BW*q +: BW] = part_brick(b_y0_q[CW-1:1], q[1]);
    assign pbz[BW*q +: BW] = part_brick(b_z0_q[CW-1:1], q[2]);
    assign b_line[PW*q +: PW] = {pbz[BW*q+1 +: LZ-1], pby[BW*q+1 +: LY-1], pbx[BW*q+1 +: LX-1]};
    assign match[q] = tag_rdata[TW*q +: TW] == {1'b1, pbz[BW*q+LZ +: BW-LZ],
                                                pby[BW*q+LY +: BW-LY], pbx[BW*q+LX +: BW-LX]};
    assign tag_we[q] = state_q == StFlush ||
                       (b_valid_q && !b_req_q && !hit && conflict == 8'd0 && missing[q]);
    assign tag_waddr[PW*q +: PW] = state_q == StFlush ? flush_idx_q : b_line[PW*q +: PW];
    assign tag_wdata[TW*q +: TW] = state_q == StFlush ? '0 : {1'b1, pbz[BW*q+LZ +: BW-LZ],
                                   pby[BW*q+LY +: BW-LY], pbx[BW*q+LX +: BW-LX]};
  end
  for (genvar p = 0; p < 8; p++) begin : g_bank
    logic [BW-1:0] bx, by, bz;
    logic [SW-1:0] raddr;
    assign bx = bank_brick(r_x0, p[0]);
    assign by = bank_brick(r_y0, p[1]);
    assign bz = bank_brick(r_z0, p[2]);
    assign raddr = {bz[LZ-1:0], by[LY-1:0], bx[LX-1:0]};
    logic unused_bank;
    assign unused_bank = ^{bx[BW-1:LX], by[BW-1:LY], bz[BW-1:LZ]};
    vrc_rc_cache_ram #(.Width(16), .Depth(1 << SW)) u_bank (
      .clk_i, .we_i(bank_we), .waddr_i(bank_waddr), .wdata_i(rd_data_i[16*p +: 16]),
      .raddr_i(raddr), .rdata_o(bank_rdata[16*p +: 16]));
  end

  assign needed = parts_needed(b_x0_q[1:0], b_y0_q[1:0], b_z0_q[1:0], b_clamp_q);
  assign missing = needed & ~match;
  assign hit = missing == 8'd0;

  // --- requests ------------------------------------------------------------
  logic [7:0]    to_req_q, to_req_d;
  logic [2:0]    req_part;
  logic [FW-1:0] pending_q;
  logic [QW-1:0] req_seq_q, ret_seq_q, req_seq_d;
  always_comb begin
    req_part = 3'd0;
    for (int q = 7; q >= 0; q--) begin
      if (to_req_q[q]) req_part = 3'(q);
    end
  end
  logic [CW-1:0] nbx, nby;
  logic [23:0]   brick_index;
  logic [BW-1:0] rq_x, rq_y, rq_z;
  assign nbx = cfg_nx_i[CW:1] + CW'(cfg_nx_i[0]);
  assign nby = cfg_ny_i[CW:1] + CW'(cfg_ny_i[0]);
  always_comb begin
    {rq_x, rq_y, rq_z} = '0;
    for (int q = 0; q < 8; q++) begin
      if (req_part == 3'(q)) begin
        rq_x = pbx[BW*q +: BW];
        rq_y = pby[BW*q +: BW];
        rq_z = pbz[BW*q +: BW];
      end
    end
  end
  assign brick_index = 24'(rq_x) + 24'(nbx) * (24'(rq_y) + 24'(nby) * 24'(rq_z));
  assign req_valid_o = b_valid_q && b_req_q && to_req_q != 8'd0 && pending_q != '1;
  assign req_write_o = 1'b0;
  assign req_wdata_o = '0;
  assign req_addr_o = {cfg_base_i[23:3] + brick_index[20:0], 3'b000};
  assign req_tag_o = {1'b0, req_part};
  logic req_fire;
  assign req_fire = req_valid_o && req_ready_i;
  always_comb begin
    to_req_d = to_req_q;
    if (req_fire) to_req_d[req_part] = 1'b0;
  end
  assign req_seq_d = req_seq_q + QW'(req_fire);

  // The bursts in flight, in request order: the line each fills.
  logic [SW-1:0] fly_q [1 << FW];
  logic [FW-1:0] fly_wr_q, fly_rd_q;
  logic          fill;
  assign fill = rd_valid_i && pending_q != '0;
  assign bank_we = fill;
  assign bank_waddr = fly_q[fly_rd_q];

  // --- the queue -----------------------------------------------------------
  logic [CellW-1:0]    cq_q [NC];
  logic [LogCells-1:0] cq_wr_q, cq_rd_q;
  logic [LogCells:0]   cq_n_q;
  logic                b_push, q_pop, head_ready, o_fire;
  logic [CellW-1:0]    head;
  logic [QW-1:0]       head_need, head_wait;
  logic [CW-1:0]       h_x0, h_y0, h_z0;
  logic [2:0]          h_clamp;
  logic [PayloadWidth-1:0] h_payload;
  assign head = cq_q[cq_rd_q];
  assign {head_need, h_z0, h_y0, h_x0, h_clamp, h_payload} = head;
  assign head_wait = ret_seq_q - head_need;   // >= 0 (top bit clear): its bursts are in
  assign head_ready = cq_n_q != '0 && !head_wait[QW-1];
  assign b_push = b_valid_q && cq_n_q != (LogCells + 1)'(NC) &&
                  ((!b_req_q && hit) || (b_req_q && to_req_d == 8'd0));

  // --- the output: the banks read as the cell leaves the queue ------------
  logic                    o_valid_q;
  logic [CW-1:0]           o_x0_q, o_y0_q, o_z0_q;
  logic [2:0]              o_clamp_q;
  logic [PayloadWidth-1:0] o_payload_q;
  assign o_fire = o_valid_q && out_ready_i;
  assign q_pop = head_ready && (!o_valid_q || out_ready_i);
  assign r_x0 = q_pop ? h_x0 : o_x0_q;
  assign r_y0 = q_pop ? h_y0 : o_y0_q;
  assign r_z0 = q_pop ? h_z0 : o_z0_q;
  for (genvar n = 0; n < 8; n++) begin : g_corner
    logic [2:0] par;
    assign par[0] = o_x0_q[0] ^ (n[0] && !o_clamp_q[0]);
    assign par[1] = o_y0_q[0] ^ (n[1] && !o_clamp_q[1]);
    assign par[2] = o_z0_q[0] ^ (n[2] && !o_clamp_q[2]);
    assign out_vox_o[16*n +: 16] = bank_rdata[16*par +: 16];
  end
  assign out_valid_o = o_valid_q;
  assign out_payload_o = o_payload_q;

  logic empty;
  assign empty = !b_valid_q && cq_n_q == '0 && !o_valid_q && pending_q == '0;
  assign in_ready_o = state_q == StRun && !flush_i && (!b_valid_q || b_push);
  assign accept = in_valid_i && in_ready_o;

  logic [7:0] push_parts, done_parts;
  assign push_parts = b_push ? needed : 8'd0;
  assign done_parts = o_fire ? parts_needed(o_x0_q[1:0], o_y0_q[1:0], o_z0_q[1:0], o_clamp_q) : 8'd0;

  logic [CW:0] nx1, ny1, nz1;
  assign nx1 = {1'b0, in_x0_i} + 1'b1;
  assign ny1 = {1'b0, in_y0_i} + 1'b1;
  assign nz1 = {1'b0, in_z0_i} + 1'b1;

  // The users of each line: + 1 as a cell enters the queue, - 1 as it leaves
  // the output. A cell uses at most one line of each part.
  // A missing brick conflicts when its line has users.
  for (genvar q = 0; q < 8; q++) begin : g_users
    // Line l's count, an unpacked array (a packed vector indexed by line
    // cost Verilator's model a wide dynamic slice a clock); a reset clears
    // every element, so Yosys keeps it as registers (mem2reg: the same
    // flip-flops the vector had, without its warning).
    (* mem2reg *) logic [RW-1:0] users_q [1 << PW];
    logic [PW-1:0] inc_line, dec_line;
    assign inc_line = b_line[PW*q +: PW];
    assign dec_line = part_line(o_x0_q, o_y0_q, o_z0_q, 3'(q));
    assign conflict[q] = missing[q] && users_q[inc_line] != '0;
    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        for (int i = 0; i < (1 << PW); i++) users_q[i] <= '0;
      end else if (push_parts[q] && done_parts[q] && inc_line == dec_line) begin
        // both: unchanged
      end else begin
        if (push_parts[q]) users_q[inc_line] <= users_q[inc_line] + 1'b1;
        if (done_parts[q]) users_q[dec_line] <= users_q[dec_line] - 1'b1;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (b_push) cq_q[cq_wr_q] <= {req_seq_d, b_z0_q, b_y0_q, b_x0_q, b_clamp_q, b_payload_q};
    if (req_fire) begin
      fly_q[fly_wr_q] <= {pbz[BW*req_part +: LZ], pby[BW*req_part +: LY],
                          pbx[BW*req_part +: LX]};
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q <= StFlush;
      flush_idx_q <= '0;
      b_valid_q <= 1'b0;
      b_first_q <= 1'b0;
      b_req_q <= 1'b0;
      b_x0_q <= '0;
      b_y0_q <= '0;
      b_z0_q <= '0;
      b_clamp_q <= '0;
      b_payload_q <= '0;
      to_req_q <= '0;
      pending_q <= '0;
      req_seq_q <= '0;
      ret_seq_q <= '0;
      fly_wr_q <= '0;
      fly_rd_q <= '0;
      cq_wr_q <= '0;
      cq_rd_q <= '0;
      cq_n_q <= '0;
      o_valid_q <= 1'b0;
      o_x0_q <= '0;
      o_y0_q <= '0;
      o_z0_q <= '0;
      o_clamp_q <= '0;
      o_payload_q <= '0;
      cnt_hits_o <= '0;
      cnt_misses_o <= '0;
      cnt_bursts_o <= '0;
      err_o <= 1'b0;
    end else begin
      if (state_q == StFlush) begin
        flush_idx_q <= flush_idx_q + 1'b1;
        if (flush_idx_q == PW'((1 << PW) - 1)) state_q <= StRun;
      end else if (flush_i && empty) begin
        state_q <= StFlush;
        flush_idx_q <= '0;
      end
      // Stage B: a miss without conflict writes its tags and starts its
      // requests; the cell enters the queue when its last one is sent.
      if (b_valid_q && !b_req_q && b_first_q) begin
        b_first_q <= 1'b0;
        if (hit) cnt_hits_o <= cnt_hits_o + 1'b1;
        else cnt_misses_o <= cnt_misses_o + 1'b1;
      end
      if (b_valid_q && !b_req_q && !hit && conflict == 8'd0) begin
        b_req_q <= 1'b1;
        to_req_q <= missing;
      end else begin
        to_req_q <= to_req_d;
      end
      pending_q <= pending_q + FW'(req_fire) - FW'(fill);
      req_seq_q <= req_seq_d;
      if (req_fire) begin
        fly_wr_q <= fly_wr_q + 1'b1;
        cnt_bursts_o <= cnt_bursts_o + 1'b1;
      end
      if (fill) begin
        fly_rd_q <= fly_rd_q + 1'b1;
        ret_seq_q <= ret_seq_q + 1'b1;
      end
      if (cnt_clear_i) begin
        cnt_hits_o <= '0;
        cnt_misses_o <= '0;
        cnt_bursts_o <= '0;
      end
      if (accept) begin
        b_valid_q <= 1'b1;
        b_first_q <= 1'b1;
        b_req_q <= 1'b0;
        b_x0_q <= in_x0_i;
        b_y0_q <= in_y0_i;
        b_z0_q <= in_z0_i;
        b_clamp_q <= {nz1 >= cfg_nz_i, ny1 >= cfg_ny_i, nx1 >= cfg_nx_i};
        b_payload_q <= in_payload_i;
        if (nx1 > cfg_nx_i || ny1 > cfg_ny_i || nz1 > cfg_nz_i) err_o <= 1'b1;
      end else if (b_push) begin
        b_valid_q <= 1'b0;
        b_req_q <= 1'b0;
      end
      // The queue and the output.
      if (b_push) cq_wr_q <= cq_wr_q + 1'b1;
      if (q_pop) cq_rd_q <= cq_rd_q + 1'b1;
      cq_n_q <= cq_n_q + (LogCells + 1)'(b_push) - (LogCells + 1)'(q_pop);
      if (q_pop) begin
        o_valid_q <= 1'b1;
        o_x0_q <= h_x0;
        o_y0_q <= h_y0;
        o_z0_q <= h_z0;
        o_clamp_q <= h_clamp;
        o_payload_q <= h_payload;
      end else if (o_fire) begin
        o_valid_q <= 1'b0;
      end
      if (rd_valid_i && !fill) err_o <= 1'b1;
    end
  end

  logic unused_ok;
  assign unused_ok = ^{rd_tag_i, brick_index[23:21], cfg_base_i[2:0]};

`ifdef VRC_ASSERT
  // Never a fill of a line a queued or shown cell uses (the users count),
  // and a request the controller holds off keeps its address.
  logic          held_q;
  logic [23:0]   held_addr_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      held_q <= 1'b0;
      held_addr_q <= '0;
    end else begin
      held_q <= req_valid_o && !req_ready_i;
      held_addr_q <= req_addr_o;
      assert (!(held_q && !(req_valid_o && req_addr_o == held_addr_q)))
        else $error("vrc_rc_cache_nb: a held request changed");
      assert (!(b_push && q_pop && cq_n_q == '0)) else $error("vrc_rc_cache_nb: pop of an empty queue");
    end
  end
  initial begin
    assert (LX >= 2 && LY >= 2 && LZ >= 2) else $error("vrc_rc_cache_nb: L* below 2");
  end
`endif
endmodule
