// SPDX-License-Identifier: MIT
// The ray-casting core's voxel cache (docs/RAYCAST.md "Volume layout and
// voxel cache"). It takes a stream of trilinear cells, the floor corner
// (x0, y0, z0) of each sample and a payload carried through, and returns
// the cell's eight corner voxels, reading the volume from board SDRAM
// through the controller's client port (rtl/raycast/vrc_rc_sdram.sv).
//
// Layout (host/core/volume_layout.h, the same function): the volume is
// stored as bricks of 2 x 2 x 2 voxels, one 8-word burst each, brick
// (bx, by, bz) at word base + 8 * (bx + NBx * (by + NBy * bz)) with
// NBa = ceil(Na / 2); voxel (x, y, z) is word (x & 1) + 2 (y & 1) + 4 (z & 1)
// of its brick's burst.
//
// Organisation: direct mapped, a line a brick (8 voxels, 128 bits), 2^(LX +
// LY + LZ) lines; brick (bx, by, bz) goes to line {bz, by, bx} taken modulo
// 2^LZ, 2^LY, 2^LX (a torus of bricks, so that nearby bricks never share a
// line). The data are 8 banks by voxel parity: a cell's 8 corners always
// have 8 different parities, so each bank gives one corner a clock. The
// tags are 8 parts by brick parity: the bricks a cell touches (1, 2, 4 or
// 8; two on an axis where x0 is odd) differ in parity on each axis they
// span, so each part checks at most one of them a clock. A cell is looked
// up in one clock; on a miss the cache requests every missing brick back to
// back (req_tag = the tag part), writes each burst as it returns, and looks
// the cell up again (stall on miss: no cell passes another).
//
// Corner n of a cell (out_vox_o bits 16n + 15 : 16n) is voxel
// (x0 + (n & 1), y0 + ((n >> 1) & 1), z0 + (n >> 2)), each coordinate
// clamped to the volume's last voxel as the contract's x1 = min(x0 + 1,
// Nx - 1) (docs/DATAPATH.md "The trilinear value").
//
// Sizes: the default 512 lines hold 4096 voxels (8 KiB) in 8 banks of
// 512 x 16 (16 iCE40 block RAMs) and 512 tags of 16 bits in 8 parts of 64
// (8 block RAMs).
module vrc_rc_cache #(
  parameter int CoordWidth   = 9,   // voxel coordinates 0 .. 2^CoordWidth - 1
  parameter int LX           = 3,   // log2 of the lines along each axis (>= 2)
  parameter int LY           = 3,
  parameter int LZ           = 3,
  parameter int PayloadWidth = 24
) (
  input  logic                    clk_i,
  input  logic                    rst_ni,
  // Configuration, held while cells flow: the volume's dims in voxels and
  // its base word address in SDRAM (a multiple of 8).
  input  logic [CoordWidth:0]     cfg_nx_i,
  input  logic [CoordWidth:0]     cfg_ny_i,
  input  logic [CoordWidth:0]     cfg_nz_i,
  input  logic [23:0]             cfg_base_i,
  // Invalidate every line (a new volume or base): taken when no cell is in
  // the cache; in_ready_o stays low until it is done (2^(LX+LY+LZ-3) clocks).
  input  logic                    flush_i,
  // Cells in.
  input  logic                    in_valid_i,
  output logic                    in_ready_o,
  input  logic [CoordWidth-1:0]   in_x0_i,
  input  logic [CoordWidth-1:0]   in_y0_i,
  input  logic [CoordWidth-1:0]   in_z0_i,
  input  logic [PayloadWidth-1:0] in_payload_i,
  // The cells' corners out, in the order they came in.
  output logic                    out_valid_o,
  input  logic                    out_ready_i,
  output logic [127:0]            out_vox_o,
  output logic [PayloadWidth-1:0] out_payload_o,
  // The SDRAM controller's client port (reads only).
  output logic                    req_valid_o,
  input  logic                    req_ready_i,
  output logic                    req_write_o,
  output logic [23:0]             req_addr_o,
  output logic [127:0]            req_wdata_o,
  output logic [3:0]              req_tag_o,
  input  logic                    rd_valid_i,
  input  logic [127:0]            rd_data_i,
  input  logic [3:0]              rd_tag_i,
  // Counters (cleared by reset and cnt_clear_i): cells found whole in the
  // cache at their first look-up, cells that were not, bursts requested.
  input  logic                    cnt_clear_i,
  output logic [31:0]             cnt_hits_o,
  output logic [31:0]             cnt_misses_o,
  output logic [31:0]             cnt_bursts_o,
  // Sticky protocol error: a burst returned that was not asked for, or a
  // cell outside the configured dims.
  output logic                    err_o
);
  localparam int CW = CoordWidth;
  localparam int BW = CoordWidth - 1;        // brick coordinate bits
  localparam int SW = LX + LY + LZ;          // line index bits
  localparam int PW = SW - 3;                // index bits within a tag part
  localparam int TW = 1 + 3 * BW - SW;       // valid bit and the tag proper

  typedef enum logic [1:0] {
    StFlush  = 2'd0,
    StRun    = 2'd1,
    StFill   = 2'd2,
    StReread = 2'd3
  } state_e;

  // --- the cell in the look-up stage (B) ---------------------------------
  state_e                  state_q;
  logic                    b_valid_q, b_first_q;
  logic [CW-1:0]           b_x0_q, b_y0_q, b_z0_q;
  logic [2:0]              b_clamp_q;                 // {z, y, x}
  logic [PayloadWidth-1:0] b_payload_q;

  // Per axis: the brick of tag part q (q = the brick's parity on that axis),
  // and the brick of data bank p (p = the voxel's parity).
  function automatic logic [BW-1:0] part_brick(input logic [BW-1:0] lo, input logic q);
    part_brick = (q == lo[0]) ? lo : lo + 1'b1;
  endfunction
  function automatic logic [BW-1:0] bank_brick(input logic [CW-1:0] c0, input logic p);
    bank_brick = (!p && c0[0]) ? c0[CW-1:1] + 1'b1 : c0[CW-1:1];
  endfunction
  // Whether tag part q is needed on an axis: the floor's brick, and its +
  // neighbour where c0 is odd and not clamped.
  function automatic logic part_needed(input logic [1:0] c0, input logic clamp,
                                       input logic q);
    part_needed = (q == c0[1]) || (c0[0] && !clamp);
  endfunction

  // --- what the RAMs read: the next stage-B cell -------------------------
  logic          accept;
  logic [CW-1:0] n_x0, n_y0, n_z0;
  assign n_x0 = accept ? in_x0_i : b_x0_q;
  assign n_y0 = accept ? in_y0_i : b_y0_q;
  assign n_z0 = accept ? in_z0_i : b_z0_q;

  logic [8*TW-1:0]    tag_rdata;   // part q at TW q
  logic [127:0]       bank_rdata;  // bank p at 16 p
  logic [7:0]         tag_we;
  logic [PW-1:0]  tag_waddr;
  logic [TW-1:0]  tag_wdata;
  logic           bank_we;
  logic [SW-1:0]  bank_waddr;

  for (genvar q = 0; q < 8; q++) begin : g_part
    logic [BW-1:0] bx, by, bz;
    logic [PW-1:0] raddr;
    assign bx = part_brick(n_x0[CW-1:1], q[0]);
    assign by = part_brick(n_y0[CW-1:1], q[1]);
    assign bz = part_brick(n_z0[CW-1:1], q[2]);
    assign raddr = {bz[LZ-1:1], by[LY-1:1], bx[LX-1:1]};
    logic unused_part;  // the parity (the part itself) and the tag bits
    assign unused_part = ^{bx[BW-1:LX], bx[0], by[BW-1:LY], by[0], bz[BW-1:LZ], bz[0]};
    vrc_rc_cache_ram #(.Width(TW), .Depth(1 << PW)) u_tag (
      .clk_i, .we_i(tag_we[q]), .waddr_i(tag_waddr), .wdata_i(tag_wdata),
      .raddr_i(raddr), .rdata_o(tag_rdata[TW*q +: TW]));
  end
  for (genvar p = 0; p < 8; p++) begin : g_bank
    logic [BW-1:0] bx, by, bz;
    logic [SW-1:0] raddr;
    assign bx = bank_brick(n_x0, p[0]);
    assign by = bank_brick(n_y0, p[1]);
    assign bz = bank_brick(n_z0, p[2]);
    assign raddr = {bz[LZ-1:0], by[LY-1:0], bx[LX-1:0]};
    logic unused_bank;  // the tag bits
    assign unused_bank = ^{bx[BW-1:LX], by[BW-1:LY], bz[BW-1:LZ]};
    vrc_rc_cache_ram #(.Width(16), .Depth(1 << SW)) u_bank (
      .clk_i, .we_i(bank_we), .waddr_i(bank_waddr), .wdata_i(rd_data_i[16*p +: 16]),
      .raddr_i(raddr), .rdata_o(bank_rdata[16*p +: 16]));
  end

  // --- look-up of stage B ------------------------------------------------
  logic [7:0]    needed, match;
  logic [8*BW-1:0] pbx, pby, pbz;   // stage B's brick of part q at BW q
  for (genvar q = 0; q < 8; q++) begin : g_look
    assign pbx[BW*q +: BW] = part_brick(b_x0_q[CW-1:1], q[0]);
    assign pby[BW*q +: BW] = part_brick(b_y0_q[CW-1:1], q[1]);
    assign pbz[BW*q +: BW] = part_brick(b_z0_q[CW-1:1], q[2]);
    assign needed[q] = part_needed(b_x0_q[1:0], b_clamp_q[0], q[0]) &&
                       part_needed(b_y0_q[1:0], b_clamp_q[1], q[1]) &&
                       part_needed(b_z0_q[1:0], b_clamp_q[2], q[2]);
    assign match[q] = tag_rdata[TW*q +: TW] == {1'b1, pbz[BW*q+LZ +: BW-LZ],
                                                pby[BW*q+LY +: BW-LY], pbx[BW*q+LX +: BW-LX]};
  end
  logic [7:0] missing;
  logic       hit;
  assign missing = needed & ~match;
  assign hit = missing == 8'd0;

  // Corner n reads the bank of its voxel's parity.
  for (genvar n = 0; n < 8; n++) begin : g_corner
    logic [2:0] par;
    assign par[0] = b_x0_q[0] ^ (n[0] && !b_clamp_q[0]);
    assign par[1] = b_y0_q[0] ^ (n[1] && !b_clamp_q[1]);
    assign par[2] = b_z0_q[0] ^ (n[2] && !b_clamp_q[2]);
    assign out_vox_o[16*n +: 16] = bank_rdata[16*par +: 16];
  end
  assign out_payload_o = b_payload_q;
  assign out_valid_o = state_q == StRun && b_valid_q && hit;
  assign in_ready_o = state_q == StRun && !flush_i && (!b_valid_q || (hit && out_ready_i));
  assign accept = in_valid_i && in_ready_o;

  // --- fill --------------------------------------------------------------
  logic [7:0] to_req_q;     // parts still to request
  logic [3:0] pending_q;    // bursts requested, not yet returned
  logic [2:0] req_part;
  always_comb begin
    req_part = 3'd0;
    for (int q = 7; q >= 0; q--) begin
      if (to_req_q[q]) req_part = 3'(q);
    end
  end
  // The brick's burst: base + 8 * (bx + NBx * (by + NBy * bz)).
  logic [CW-1:0] nbx, nby;
  logic [23:0]   brick_index;
  assign nbx = cfg_nx_i[CW:1] + CW'(cfg_nx_i[0]);
  assign nby = cfg_ny_i[CW:1] + CW'(cfg_ny_i[0]);
  // The bricks of the part requested (rq_*) and of the part returned (fl_*).
  logic [BW-1:0] rq_x, rq_y, rq_z, fl_x, fl_y, fl_z;
  logic [2:0]    rpart;
  assign rpart = rd_tag_i[2:0];
  always_comb begin
    {rq_x, rq_y, rq_z, fl_x, fl_y, fl_z} = '0;
    for (int q = 0; q < 8; q++) begin
      if (req_part == 3'(q)) begin
        rq_x = pbx[BW*q +: BW];
        rq_y = pby[BW*q +: BW];
        rq_z = pbz[BW*q +: BW];
      end
      if (rpart == 3'(q)) begin
        fl_x = pbx[BW*q +: BW];
        fl_y = pby[BW*q +: BW];
        fl_z = pbz[BW*q +: BW];
      end
    end
  end
  assign brick_index = 24'(rq_x) + 24'(nbx) * (24'(rq_y) + 24'(nby) * 24'(rq_z));
  assign req_valid_o = state_q == StFill && to_req_q != 8'd0;
  assign req_write_o = 1'b0;
  assign req_wdata_o = '0;
  assign req_addr_o = {cfg_base_i[23:3] + brick_index[20:0], 3'b000};
  assign req_tag_o = {1'b0, req_part};
  logic req_fire;
  assign req_fire = req_valid_o && req_ready_i;
  logic [7:0] to_req_d;
  logic [3:0] pending_d;
  always_comb begin
    to_req_d = to_req_q;
    if (req_fire) to_req_d[req_part] = 1'b0;
  end

  // A returned burst fills its part's line (the tag) and the same line of
  // every bank (the eight voxels).
  logic       fill;
  assign fill = rd_valid_i && state_q == StFill && pending_q != 4'd0;
  logic [PW-1:0] flush_idx_q;
  always_comb begin
    for (int q = 0; q < 8; q++) begin
      tag_we[q] = (state_q == StFlush) || (fill && rpart == 3'(q));
    end
  end
  assign tag_waddr = state_q == StFlush ? flush_idx_q
                   : {fl_z[LZ-1:1], fl_y[LY-1:1], fl_x[LX-1:1]};
  assign tag_wdata = state_q == StFlush ? '0
                   : {1'b1, fl_z[BW-1:LZ], fl_y[BW-1:LY], fl_x[BW-1:LX]};
  assign pending_d = pending_q + 4'(req_fire) - 4'(fill);
  assign bank_we = fill;
  assign bank_waddr = {fl_z[LZ-1:0], fl_y[LY-1:0], fl_x[LX-1:0]};

  logic [CW:0] nx1, ny1, nz1;
  assign nx1 = {1'b0, in_x0_i} + 1'b1;
  assign ny1 = {1'b0, in_y0_i} + 1'b1;
  assign nz1 = {1'b0, in_z0_i} + 1'b1;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q <= StFlush;
      flush_idx_q <= '0;
      b_valid_q <= 1'b0;
      b_first_q <= 1'b0;
      b_x0_q <= '0;
      b_y0_q <= '0;
      b_z0_q <= '0;
      b_clamp_q <= '0;
      b_payload_q <= '0;
      to_req_q <= '0;
      pending_q <= '0;
      cnt_hits_o <= '0;
      cnt_misses_o <= '0;
      cnt_bursts_o <= '0;
      err_o <= 1'b0;
    end else begin
      case (state_q)
        StFlush: begin
          flush_idx_q <= flush_idx_q + 1'b1;
          if (flush_idx_q == PW'((1 << PW) - 1)) state_q <= StRun;
        end
        StRun: begin
          if (flush_i && !b_valid_q) begin
            state_q <= StFlush;
            flush_idx_q <= '0;
          end else if (b_valid_q && !hit) begin
            state_q <= StFill;
            to_req_q <= missing;
          end
        end
        StFill: begin
          to_req_q <= to_req_d;
          pending_q <= pending_d;
          if (to_req_d == 8'd0 && pending_d == 4'd0) state_q <= StReread;
        end
        default: state_q <= StRun;   // StReread: the RAMs read stage B again
      endcase
      if (state_q == StRun && b_valid_q && b_first_q) begin
        b_first_q <= 1'b0;
        if (hit) cnt_hits_o <= cnt_hits_o + 1'b1;
        else cnt_misses_o <= cnt_misses_o + 1'b1;
      end
      if (req_fire) cnt_bursts_o <= cnt_bursts_o + 1'b1;
      if (cnt_clear_i) begin
        cnt_hits_o <= '0;
        cnt_misses_o <= '0;
        cnt_bursts_o <= '0;
      end
      if (accept) begin
        b_valid_q <= 1'b1;
        b_first_q <= 1'b1;
        b_x0_q <= in_x0_i;
        b_y0_q <= in_y0_i;
        b_z0_q <= in_z0_i;
        b_clamp_q <= {nz1 >= cfg_nz_i, ny1 >= cfg_ny_i, nx1 >= cfg_nx_i};
        b_payload_q <= in_payload_i;
        if (nx1 > cfg_nx_i || ny1 > cfg_ny_i || nz1 > cfg_nz_i) err_o <= 1'b1;
      end else if (out_valid_o && out_ready_i) begin
        b_valid_q <= 1'b0;
      end
      if (rd_valid_i && !fill) err_o <= 1'b1;
    end
  end

  // Bits of the configuration and the return port that no line needs.
  logic unused_ok;
  assign unused_ok = ^{rd_tag_i[3], brick_index[23:21], cfg_base_i[2:0]};

`ifdef VRC_ASSERT
  // Checked at each rising edge: never more bursts in flight than the eight
  // parts asked for, and a request the controller holds off keeps its
  // address.
  logic          held_q;
  logic [23:0]   held_addr_q;
  logic          assert_bad;
  assign assert_bad = (pending_q > 4'd8) ||
                      (held_q && !(req_valid_o && req_addr_o == held_addr_q));
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      held_q <= 1'b0;
      held_addr_q <= '0;
    end else begin
      held_q <= req_valid_o && !req_ready_i;
      held_addr_q <= req_addr_o;
      assert (!assert_bad) else $error("vrc_rc_cache: %0d bursts in flight, or a held request changed",
                                       pending_q);
    end
  end
  initial begin
    assert (LX >= 2 && LY >= 2 && LZ >= 2) else $error("vrc_rc_cache: L* below 2");
  end
`endif
endmodule
