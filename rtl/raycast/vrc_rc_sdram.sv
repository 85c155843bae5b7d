// SPDX-License-Identifier: MIT
// The ray-casting core's SDRAM controller: one 256 Mbit x16 SDR SDRAM
// (Micron MT48LC16M16A2-7E, 4 banks x 8192 rows x 512 columns, 16M words)
// behind a cache-line interface of 8 words. docs/SDRAM.md has the timings
// in cycles and the measured bandwidth.
//
// Client interface (all synchronous to clk_i, all outputs from registers
// except req_ready_o):
//   req_valid_i / req_ready_o   a request is taken at a rising edge where both are high
//   req_write_i                 1: write the 8 words of req_wdata_i, 0: read 8 words
//   req_addr_i[23:0]            word address (16-bit words) of the first word; must be
//                               a multiple of 8, else the request is dropped and
//                               proto_err_o is set (the memory is not touched)
//   req_wdata_i[127:0]          word k (address req_addr_i + k) in bits 16k+15:16k
//   req_tag_i[TagWidth-1:0]     returned with a read's data
//   rd_valid_o                  one clock: rd_data_o holds a read's 8 words (same
//                               layout as req_wdata_i) and rd_tag_o its tag. Reads
//                               return in request order; there is no back-pressure,
//                               the client must take them
//   init_done_o                 the power-up sequence is over (req_ready_o is low before)
//   busy_o                      a request, a refresh or a burst is in progress
//   proto_err_o                 sticky: a request was dropped (unaligned address);
//                               proto_err_clr_i clears it
// Address map: column = addr[8:0], bank = addr[10:9], row = addr[23:11], so a
// sequential stream moves to the next bank every 512 words.
//
// Policy: open row per bank. A request to a bank's open row is a hit (READ
// or WRITE at once); to another row, PRECHARGE that bank, then ACTIVE; to an
// idle bank, ACTIVE. Requests are served in order, one command a clock; the
// next request is taken while the previous one's burst is on the pins, so
// its PRECHARGE and ACTIVE on another bank overlap that burst (bank
// interleaving). Bursts of 8 (mode register BL = 8, sequential), no auto
// precharge. Every RefreshPs the controller stops taking requests, finishes
// the current one, precharges all banks and issues one AUTO REFRESH; the
// interval leaves room for the longest wait before it (docs/SDRAM.md).
module vrc_rc_sdram #(
  parameter int ClkPeriodPs = 7500,       // 133 MHz
  parameter int CasLatency  = 2,          // 2 or 3
  parameter int TagWidth    = 4,
  // The part's datasheet timings (MT48LC16M16A2-7E), in ps.
  parameter int TRcdPs      = 15000,
  parameter int TRpPs       = 15000,
  parameter int TRasPs      = 37000,
  parameter int TRcPs       = 60000,
  parameter int TRrdPs      = 14000,
  parameter int TWrPs       = 15000,
  parameter int TRfcPs      = 66000,
  parameter int TMrdCycles  = 2,
  parameter int InitPs      = 100000000,  // 100 us power-up wait
  // One AUTO REFRESH this often: below tREFI = 7.8125 us by the worst wait.
  parameter int RefreshPs   = 7000000
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  // Requests.
  input  logic                req_valid_i,
  output logic                req_ready_o,
  input  logic                req_write_i,
  input  logic [23:0]         req_addr_i,
  input  logic [127:0]        req_wdata_i,
  input  logic [TagWidth-1:0] req_tag_i,
  // Read data.
  output logic                rd_valid_o,
  output logic [127:0]        rd_data_o,
  output logic [TagWidth-1:0] rd_tag_o,
  // Status.
  output logic                init_done_o,
  output logic                busy_o,
  output logic                proto_err_o,
  input  logic                proto_err_clr_i,
  // SDRAM pins.
  output logic                sdram_cke_o,
  output logic                sdram_cs_no,
  output logic                sdram_ras_no,
  output logic                sdram_cas_no,
  output logic                sdram_we_no,
  output logic [1:0]          sdram_ba_o,
  output logic [12:0]         sdram_a_o,
  output logic [1:0]          sdram_dqm_o,
  output logic [15:0]         sdram_dq_o,
  output logic                sdram_dq_oe_o,
  input  logic [15:0]         sdram_dq_i
);
  // Cycles, rounded up (the refresh interval down).
  localparam int TRCD = (TRcdPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRP  = (TRpPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRAS = (TRasPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRC  = (TRcPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRRD = (TRrdPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TWR  = (TWrPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRFC = (TRfcPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int INIT = (InitPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int REFI = RefreshPs / ClkPeriodPs;
  localparam int BL   = 8;
  // Command-to-command gaps that the burst puts on the data pins.
  localparam int GAP_RD_RD  = BL;                   // back-to-back reads
  localparam int GAP_RD_WR  = CasLatency + BL + 1;  // read data out, one idle clock
  localparam int GAP_WR_ANY = BL;                   // write data in
  localparam int GAP_RD_PRE = BL;                   // precharge after the last beat
  localparam int GAP_WR_PRE = BL - 1 + TWR;         // last data in + tWR

  localparam int CntW  = 8;   // every gap above fits (docs/SDRAM.md)
  // The power-up counter also times tRP and tRFC (a short InitPs, as in
  // tests/formal/vrc_rc_sdram_formal.sv, must not truncate them).
  localparam int InitW = $clog2(((INIT > TRFC) ? INIT : TRFC) + 1);
  localparam int RefW  = $clog2(REFI + 1);
  typedef logic [CntW-1:0] cnt_t;

  // Load value of a down-counter for a gap of n commands (0 allows at once).
  function automatic cnt_t gap(input int n);
    gap = (n > 1) ? CntW'(n - 1) : CntW'(0);
  endfunction
  function automatic cnt_t dec(input cnt_t c);
    dec = (c == '0) ? c : c - CntW'(1);
  endfunction
  function automatic cnt_t at_least(input cnt_t c, input cnt_t floor_v);
    at_least = (c > floor_v) ? c : floor_v;
  endfunction

  // {CS#, RAS#, CAS#, WE#}
  localparam logic [3:0] CMD_NOP   = 4'b0111;
  localparam logic [3:0] CMD_ACT   = 4'b0011;
  localparam logic [3:0] CMD_READ  = 4'b0101;
  localparam logic [3:0] CMD_WRITE = 4'b0100;
  localparam logic [3:0] CMD_PRE   = 4'b0010;
  localparam logic [3:0] CMD_REF   = 4'b0001;
  localparam logic [3:0] CMD_MODE  = 4'b0000;
  localparam logic [3:0] CMD_INH   = 4'b1111;
  // Mode register: write bursts as programmed, CAS latency, sequential, BL 8.
  localparam logic [2:0]  CL_CODE   = CasLatency[2:0];
  localparam logic [12:0] MODE_WORD = {3'b000, 1'b0, 2'b00, CL_CODE, 1'b0, 3'b011};

  typedef enum logic [2:0] {
    StPowerUp = 3'd0,   // 100 us of COMMAND INHIBIT
    StInitPre = 3'd1,   // PRECHARGE ALL
    StInitRf1 = 3'd2,   // AUTO REFRESH
    StInitRf2 = 3'd3,   // AUTO REFRESH
    StInitMrs = 3'd4,   // LOAD MODE REGISTER
    StRun     = 3'd5
  } state_e;

  state_e             state_d, state_q;
  logic [InitW-1:0]   init_cnt_d, init_cnt_q;
  // The request being served.
  logic               cur_valid_d, cur_valid_q;
  logic               cur_write_q;
  logic [1:0]         cur_bank_q;
  logic [12:0]        cur_row_q;
  logic [8:0]         cur_col_q;
  logic [127:0]       cur_wdata_q;
  logic [TagWidth-1:0] cur_tag_q;
  // Bank state and the timers that say when a command may go out.
  logic [3:0]         open_d, open_q;
  logic [12:0]        row_q [4];
  logic               row_set;
  logic [4*CntW-1:0]  act_cnt_d, act_cnt_q;  // ACTIVE allowed (tRC, tRP)
  logic [4*CntW-1:0]  rw_cnt_d, rw_cnt_q;    // READ/WRITE allowed (tRCD)
  logic [4*CntW-1:0]  pre_cnt_d, pre_cnt_q;  // PRECHARGE allowed (tRAS, tWR, burst)
  cnt_t               rrd_cnt_d, rrd_cnt_q;  // ACTIVE to another bank (tRRD)
  cnt_t               rd_cnt_d, rd_cnt_q;    // READ allowed (data pins)
  cnt_t               wr_cnt_d, wr_cnt_q;    // WRITE allowed (data pins)
  cnt_t               cmd_cnt_d, cmd_cnt_q;  // any command (tRFC, tMRD)
  // Refresh.
  logic [RefW-1:0]    ref_cnt_d, ref_cnt_q;
  logic               ref_pend_d, ref_pend_q;
  logic               ref_pre_done_d, ref_pre_done_q;  // PRECHARGE ALL issued
  // The command going out at this edge.
  logic [3:0]         cmd;
  logic [1:0]         cmd_ba;
  logic [12:0]        cmd_a;
  logic               issue_rw, issue_rd, issue_wr, issue_act, issue_pre, issue_pre_all;
  logic               issue_ref;
  logic               take, take_ok, row_hit;
  // Pins.
  logic [3:0]         cmd_q;
  logic [1:0]         ba_q;
  logic [12:0]        a_q;
  logic [1:0]         dqm_q;
  logic [15:0]        dq_q;
  logic               dq_oe_q;
  // Write beats after the first, read beats expected, read capture.
  logic [111:0]       wshift_q;
  logic [2:0]         wbeats_q;       // beats still to drive after this one
  logic [CasLatency:0] rpipe_v_q;
  logic [(CasLatency+1)*TagWidth-1:0] rpipe_tag_q;  // tag i at [i*TagWidth +: TagWidth]
  logic [3:0]         cap_cnt_q;      // beats still to capture
  logic [127:0]       cap_data_q;
  logic [TagWidth-1:0] cap_tag_q;
  logic               rd_valid_q;
  logic [TagWidth-1:0] rd_tag_q;
  logic               proto_err_q;

  logic all_pre_ok, all_act_ok;
  assign all_pre_ok = (pre_cnt_q == '0);  // every bank's counter at 0
  assign all_act_ok = (act_cnt_q == '0);

  // The current request's bank's timers.
  cnt_t cur_act_cnt, cur_rw_cnt, cur_pre_cnt;
  assign cur_act_cnt = act_cnt_q[cur_bank_q*CntW +: CntW];
  assign cur_rw_cnt  = rw_cnt_q[cur_bank_q*CntW +: CntW];
  assign cur_pre_cnt = pre_cnt_q[cur_bank_q*CntW +: CntW];

  // The command of this edge: initialisation, else the current request's
  // next step, else a refresh.
  assign row_hit = open_q[cur_bank_q] && (row_q[cur_bank_q] == cur_row_q);
  always_comb begin
    cmd           = CMD_NOP;
    cmd_ba        = 2'b00;
    cmd_a         = 13'd0;
    issue_rd      = 1'b0;
    issue_wr      = 1'b0;
    issue_act     = 1'b0;
    issue_pre     = 1'b0;
    issue_pre_all = 1'b0;
    issue_ref     = 1'b0;
    state_d       = state_q;
    init_cnt_d    = (init_cnt_q == '0) ? init_cnt_q : init_cnt_q - 1'b1;
    unique case (state_q)
      StPowerUp: begin
        cmd = CMD_INH;
        if (init_cnt_q == '0) state_d = StInitPre;
      end
      StInitPre: begin
        cmd        = CMD_PRE;
        cmd_a[10]  = 1'b1;
        init_cnt_d = InitW'(TRP - 1);
        state_d    = StInitRf1;
      end
      StInitRf1, StInitRf2: begin
        if (init_cnt_q == '0) begin
          cmd        = CMD_REF;
          init_cnt_d = InitW'(TRFC - 1);
          if (state_q == StInitRf1) state_d = StInitRf2;
          else                      state_d = StInitMrs;
        end
      end
      StInitMrs: begin
        if (init_cnt_q == '0) begin
          cmd     = CMD_MODE;
          cmd_a   = MODE_WORD;
          state_d = StRun;
        end
      end
      default: begin  // StRun
        if (cmd_cnt_q == '0) begin
          if (cur_valid_q) begin
            cmd_ba = cur_bank_q;
            if (row_hit) begin
              if (cur_rw_cnt == '0 && (cur_write_q ? wr_cnt_q == '0 : rd_cnt_q == '0)) begin
                cmd      = cur_write_q ? CMD_WRITE : CMD_READ;
                cmd_a    = {4'b0000, cur_col_q};  // A10 low: no auto precharge
                issue_rd = !cur_write_q;
                issue_wr = cur_write_q;
              end
            end else if (open_q[cur_bank_q]) begin
              if (cur_pre_cnt == '0) begin
                cmd       = CMD_PRE;
                issue_pre = 1'b1;
              end
            end else if (cur_act_cnt == '0 && rrd_cnt_q == '0) begin
              cmd       = CMD_ACT;
              cmd_a     = cur_row_q;
              issue_act = 1'b1;
            end
          end else if (ref_pend_q) begin
            if (!ref_pre_done_q) begin
              if (all_pre_ok) begin
                cmd           = CMD_PRE;
                cmd_a[10]     = 1'b1;
                issue_pre_all = 1'b1;
              end
            end else if (all_act_ok) begin
              cmd       = CMD_REF;
              issue_ref = 1'b1;
            end
          end
        end
      end
    endcase
  end
  assign issue_rw = issue_rd | issue_wr;

  // A request is taken when the slot is free or frees at this edge.
  assign take_ok     = (state_q == StRun) && !ref_pend_q && (!cur_valid_q || issue_rw);
  assign req_ready_o = take_ok;
  assign take        = req_valid_i && take_ok && (req_addr_i[2:0] == 3'b000);
  assign cur_valid_d = take ? 1'b1 : (issue_rw ? 1'b0 : cur_valid_q);
  assign row_set     = issue_act;

  // Timers: each counts down to 0; a command raises the ones it constrains.
  // Each is assigned once (no variable read back after a write in the same
  // block, which would retrigger the block under Icarus).
  logic [3:0] sel, closing, opening;
  assign sel     = 4'b0001 << cur_bank_q;
  assign closing = issue_pre_all ? 4'b1111 : (issue_pre ? sel : 4'b0000);
  assign opening = issue_act ? sel : 4'b0000;
  assign open_d  = (open_q & ~closing) | opening;
  always_comb begin
    for (int k = 0; k < 4; k++) begin
      // ACTIVE: tRP after a PRECHARGE, tRC after an ACTIVE, tRFC after a refresh.
      act_cnt_d[k*CntW +: CntW] = at_least(
          at_least(dec(act_cnt_q[k*CntW +: CntW]), closing[k] ? gap(TRP) : '0),
          at_least(opening[k] ? gap(TRC) : '0, issue_ref ? gap(TRFC) : '0));
      rw_cnt_d[k*CntW +: CntW]  = opening[k] ? gap(TRCD) : dec(rw_cnt_q[k*CntW +: CntW]);
      // PRECHARGE: tRAS after ACTIVE, the burst after READ, tWR after WRITE.
      pre_cnt_d[k*CntW +: CntW] = at_least(dec(pre_cnt_q[k*CntW +: CntW]),
          opening[k]              ? gap(TRAS) :
          (issue_rd && sel[k])    ? gap(GAP_RD_PRE) :
          (issue_wr && sel[k])    ? gap(GAP_WR_PRE) : '0);
    end
  end
  assign rrd_cnt_d = issue_act ? gap(TRRD) : dec(rrd_cnt_q);
  assign rd_cnt_d  = at_least(dec(rd_cnt_q), issue_rd ? gap(GAP_RD_RD) :
                                             issue_wr ? gap(GAP_WR_ANY) : '0);
  assign wr_cnt_d  = at_least(dec(wr_cnt_q), issue_rd ? gap(GAP_RD_WR) :
                                             issue_wr ? gap(GAP_WR_ANY) : '0);
  assign cmd_cnt_d = issue_ref ? gap(TRFC) :
                     (state_q == StInitMrs && state_d == StRun) ? gap(TMrdCycles) :
                     dec(cmd_cnt_q);

  // Refresh: due every REFI clocks from the end of initialisation.
  always_comb begin
    ref_cnt_d      = ref_cnt_q;
    ref_pend_d     = ref_pend_q;
    ref_pre_done_d = ref_pre_done_q;
    if (state_q == StRun) begin
      if (ref_cnt_q == '0) begin
        ref_cnt_d  = RefW'(REFI - 1);
        ref_pend_d = 1'b1;
      end else begin
        ref_cnt_d = ref_cnt_q - 1'b1;
      end
    end else begin
      ref_cnt_d = RefW'(REFI - 1);
    end
    if (issue_pre_all) ref_pre_done_d = 1'b1;
    if (issue_ref) begin
      ref_pend_d     = 1'b0;
      ref_pre_done_d = 1'b0;
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q        <= StPowerUp;
      init_cnt_q     <= InitW'(INIT - 1);
      cur_valid_q    <= 1'b0;
      open_q         <= '0;
      rrd_cnt_q      <= '0;
      rd_cnt_q       <= '0;
      wr_cnt_q       <= '0;
      cmd_cnt_q      <= '0;
      ref_cnt_q      <= '0;
      ref_pend_q     <= 1'b0;
      ref_pre_done_q <= 1'b0;
      act_cnt_q      <= '0;
      rw_cnt_q       <= '0;
      pre_cnt_q      <= '0;
    end else begin
      state_q        <= state_d;
      init_cnt_q     <= init_cnt_d;
      cur_valid_q    <= cur_valid_d;
      open_q         <= open_d;
      rrd_cnt_q      <= rrd_cnt_d;
      rd_cnt_q       <= rd_cnt_d;
      wr_cnt_q       <= wr_cnt_d;
      cmd_cnt_q      <= cmd_cnt_d;
      ref_cnt_q      <= ref_cnt_d;
      ref_pend_q     <= ref_pend_d;
      ref_pre_done_q <= ref_pre_done_d;
      act_cnt_q      <= act_cnt_d;
      rw_cnt_q       <= rw_cnt_d;
      pre_cnt_q      <= pre_cnt_d;
    end
  end

  // The request slot and the open rows: data registers, no reset needed.
  always_ff @(posedge clk_i) begin
    if (take) begin
      cur_write_q <= req_write_i;
      cur_bank_q  <= req_addr_i[10:9];
      cur_row_q   <= req_addr_i[23:11];
      cur_col_q   <= req_addr_i[8:0];
      cur_wdata_q <= req_wdata_i;
      cur_tag_q   <= req_tag_i;
    end
    if (row_set) row_q[cur_bank_q] <= cur_row_q;
  end

  // The pins, the write beats and the read capture.
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      cmd_q       <= CMD_INH;
      ba_q        <= 2'b00;
      a_q         <= 13'd0;
      dqm_q       <= 2'b11;
      dq_q        <= 16'd0;
      dq_oe_q     <= 1'b0;
      wshift_q    <= '0;
      wbeats_q    <= 3'd0;
      rpipe_v_q   <= '0;
      cap_cnt_q   <= 4'd0;
      cap_data_q  <= '0;
      cap_tag_q   <= '0;
      rd_valid_q  <= 1'b0;
      rd_tag_q    <= '0;
      proto_err_q <= 1'b0;
      rpipe_tag_q <= '0;
    end else begin
      cmd_q <= cmd;
      ba_q  <= cmd_ba;
      a_q   <= cmd_a;
      if (state_q == StRun) dqm_q <= 2'b00;
      // Write data: the first word with the WRITE, then one a clock.
      if (issue_wr) begin
        dq_q     <= cur_wdata_q[15:0];
        dq_oe_q  <= 1'b1;
        wshift_q <= cur_wdata_q[127:16];
        wbeats_q <= 3'd7;
      end else if (wbeats_q != 3'd0) begin
        dq_q     <= wshift_q[15:0];
        wshift_q <= {16'd0, wshift_q[111:16]};
        wbeats_q <= wbeats_q - 3'd1;
      end else begin
        dq_oe_q <= 1'b0;
      end
      // Read data: the first word CasLatency clocks after the chip takes
      // the READ, one clock after it leaves here.
      rpipe_v_q      <= {rpipe_v_q[CasLatency-1:0], issue_rd};
      rpipe_tag_q    <= {rpipe_tag_q[CasLatency*TagWidth-1:0], cur_tag_q};
      rd_valid_q <= 1'b0;
      if (rpipe_v_q[CasLatency]) begin
        cap_data_q <= {sdram_dq_i, cap_data_q[127:16]};
        cap_cnt_q  <= 4'd7;
        cap_tag_q  <= rpipe_tag_q[CasLatency*TagWidth +: TagWidth];
      end else if (cap_cnt_q != 4'd0) begin
        cap_data_q <= {sdram_dq_i, cap_data_q[127:16]};
        cap_cnt_q  <= cap_cnt_q - 4'd1;
        if (cap_cnt_q == 4'd1) begin
          rd_valid_q <= 1'b1;
          rd_tag_q   <= cap_tag_q;
        end
      end
      if (proto_err_clr_i) proto_err_q <= 1'b0;
      if (req_valid_i && take_ok && req_addr_i[2:0] != 3'b000) proto_err_q <= 1'b1;
    end
  end

`ifdef VRC_ASSERT
  // The pins against the datasheet (vrc_rc_sdram_check.sv, its own copy of
  // the part's timings): in every simulation of the controller, beside the
  // chip model's checker (sim/sdram/) where there is one.
  logic [16:0] check_viol;
  logic        check_err;
  vrc_rc_sdram_check #(.ClkPeriodPs(ClkPeriodPs), .CasLatency(CasLatency)) u_check (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .cke_i  (sdram_cke_o),
    .cs_ni  (sdram_cs_no),
    .ras_ni (sdram_ras_no),
    .cas_ni (sdram_cas_no),
    .we_ni  (sdram_we_no),
    .ba_i   (sdram_ba_o),
    .a_i    (sdram_a_o),
    .dqm_i  (sdram_dqm_o),
    .dq_oe_i(sdram_dq_oe_o),
    .viol_o (check_viol),
    .err_o  (check_err)
  );
  logic unused_check;
  assign unused_check = ^{check_viol, check_err};
  // The scheduler's own invariants.
  logic [5:0] issued;
  assign issued = {issue_rd, issue_wr, issue_act, issue_pre, issue_pre_all, issue_ref};
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (rst_ni) begin
      assert ((issued & (issued - 6'd1)) == 6'd0) else $error("vrc_rc_sdram: two commands in one clock");
      if (issue_act) assert (!open_q[cur_bank_q]) else $error("vrc_rc_sdram: ACTIVE to an open bank");
      if (issue_rw) assert (row_hit && cur_rw_cnt == '0)
        else $error("vrc_rc_sdram: READ/WRITE without its row open for tRCD");
      if (issue_ref) assert (open_q == 4'b0000) else $error("vrc_rc_sdram: AUTO REFRESH with a row open");
      if (issue_wr) assert (rpipe_v_q == '0 && cap_cnt_q == 4'd0 && wbeats_q == 3'd0)
        else $error("vrc_rc_sdram: WRITE while a burst is on the data pins");
    end
  end
`endif

  assign rd_valid_o    = rd_valid_q;
  assign rd_data_o     = cap_data_q;
  assign rd_tag_o      = rd_tag_q;
  assign init_done_o   = (state_q == StRun);
  assign busy_o        = (state_q != StRun) || cur_valid_q || ref_pend_q || (rpipe_v_q != '0) ||
                         (cap_cnt_q != 4'd0) || rd_valid_q || (wbeats_q != 3'd0) || dq_oe_q;
  assign proto_err_o   = proto_err_q;
  assign sdram_cke_o   = 1'b1;
  assign sdram_cs_no   = cmd_q[3];
  assign sdram_ras_no  = cmd_q[2];
  assign sdram_cas_no  = cmd_q[1];
  assign sdram_we_no   = cmd_q[0];
  assign sdram_ba_o    = ba_q;
  assign sdram_a_o     = a_q;
  assign sdram_dqm_o   = dqm_q;
  assign sdram_dq_o    = dq_q;
  assign sdram_dq_oe_o = dq_oe_q;
endmodule : vrc_rc_sdram
