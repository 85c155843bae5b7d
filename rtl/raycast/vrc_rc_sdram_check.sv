// SPDX-License-Identifier: MIT
// The SDRAM protocol checker: watches the command pins of one MT48LC16M16A2
// (docs/SDRAM.md) and flags every edge where a datasheet rule is broken. It
// is the RTL-side twin of the C++ chip model's checker (sim/sdram/): its own
// copy of the datasheet's numbers (only the clock period and the CAS latency
// come from the board), so a controller whose timing is wrong cannot make it
// agree. vrc_rc_sdram instantiates it under VRC_ASSERT, so it runs in every
// simulation of the controller (Verilator --assert, Icarus -DVRC_ASSERT);
// it is synthesizable (counters and compares), and tests/formal/
// vrc_rc_sdram_formal.sv asserts viol_o == 0 for BMC.
//
// The pins are sampled at each rising edge, as the chip samples them. A
// counter per event (ACTIVE, PRECHARGE, READ, WRITE per bank; REFRESH, LOAD
// MODE) holds the edges since it, saturating; a command is checked against
// them at its edge. viol_o names the rules broken at this edge (bit order
// below), err_o is sticky. What is checked:
//   CKE     CKE low (power-down and self refresh are not used)
//   INIT    a command before InitPs of NOP/INHIBIT after reset, or out of the
//           power-up order PRECHARGE ALL, >= 2 AUTO REFRESH, LOAD MODE; or
//           ACTIVE/READ/WRITE before the mode register is loaded
//   MODE    LOAD MODE with another word than BL 8, sequential, CasLatency,
//           burst writes (the beat rules below assume it), or BA != 0
//   TRCD    READ/WRITE sooner than tRCD after the bank's ACTIVE
//   TRP     ACTIVE sooner than tRP after the bank's PRECHARGE; AUTO REFRESH
//           sooner than tRP after any PRECHARGE
//   TRAS    PRECHARGE of an open bank sooner than tRAS after its ACTIVE
//   TRASMAX a row open longer than tRAS max (120 us)
//   TRC     ACTIVE sooner than tRC after the same bank's ACTIVE
//   TRRD    ACTIVE sooner than tRRD after another bank's ACTIVE
//   TWR     PRECHARGE sooner than tWR after the bank's last write beat
//   TMRD    any command sooner than tMRD after LOAD MODE
//   TRFC    any command sooner than tRFC after AUTO REFRESH
//   REFI    more than tREFI between AUTO REFRESH commands (from the power-up's
//           second one: 8192 in 64 ms, checked as a maximum gap)
//   BANK    READ/WRITE to a bank with no open row, ACTIVE to an open bank,
//           AUTO REFRESH or LOAD MODE with a row open
//   DQ      the controller drives DQ at an edge where the chip drives read
//           data (CL .. CL + 7 edges after a READ)
//   WBEAT   a write beat (the WRITE's edge and the 7 after it) with DQ not
//           driven and DQM not masking it
//   UNSUP   BURST TERMINATE, or READ/WRITE with auto precharge (A10): this
//           checker does not model them, and the controller does not use them
module vrc_rc_sdram_check #(
  parameter int ClkPeriodPs = 7500,
  parameter int CasLatency  = 2,
  // MT48LC16M16A2-7E, in ps (docs/SDRAM.md's table).
  parameter int TRcdPs      = 15000,
  parameter int TRpPs       = 15000,
  parameter int TRasPs      = 37000,
  parameter int TRasMaxPs   = 120000000,
  parameter int TRcPs       = 60000,
  parameter int TRrdPs      = 14000,
  parameter int TWrPs       = 15000,
  parameter int TRfcPs      = 66000,
  parameter int TMrdCycles  = 2,
  parameter int TRefiPs     = 7812500,
  parameter int InitPs      = 100000000
) (
  input logic        clk_i,
  input logic        rst_ni,
  input logic        cke_i,
  input logic        cs_ni,
  input logic        ras_ni,
  input logic        cas_ni,
  input logic        we_ni,
  input logic [1:0]  ba_i,
  input logic [12:0] a_i,
  input logic [1:0]  dqm_i,
  input logic        dq_oe_i,      // the controller drives DQ
  output logic [16:0] viol_o,      // rules broken at this edge
  output logic        err_o        // sticky: some rule was broken
);
  localparam int V_CKE = 0, V_INIT = 1, V_MODE = 2, V_TRCD = 3, V_TRP = 4, V_TRAS = 5,
                 V_TRASMAX = 6, V_TRC = 7, V_TRRD = 8, V_TWR = 9, V_TMRD = 10, V_TRFC = 11,
                 V_REFI = 12, V_BANK = 13, V_DQ = 14, V_WBEAT = 15, V_UNSUP = 16;
  // Clocks, rounded up; tREFI and tRAS max down (they are maxima).
  localparam int TRCD   = (TRcdPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRP    = (TRpPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRAS   = (TRasPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRASMX = TRasMaxPs / ClkPeriodPs;
  localparam int TRC    = (TRcPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRRD   = (TRrdPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TWR    = (TWrPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TRFC   = (TRfcPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int TREFI  = TRefiPs / ClkPeriodPs;
  localparam int INIT   = (InitPs + ClkPeriodPs - 1) / ClkPeriodPs;
  localparam int BL     = 8;
  localparam int CW     = 16;  // every count above fits (17142 at 7 ns)
  typedef logic [CW-1:0] cnt_t;
  localparam cnt_t CMAX = '1;
  localparam logic [12:0] MODE_WORD = {6'b000000, 3'(CasLatency), 1'b0, 3'b011};

  // The command at this edge.
  logic is_act, is_rd, is_wr, is_pre, is_ref, is_mrs, is_bst, is_cmd;
  assign is_cmd = !cs_ni && !(ras_ni && cas_ni && we_ni);
  assign is_act = !cs_ni && {ras_ni, cas_ni, we_ni} == 3'b011;
  assign is_rd  = !cs_ni && {ras_ni, cas_ni, we_ni} == 3'b101;
  assign is_wr  = !cs_ni && {ras_ni, cas_ni, we_ni} == 3'b100;
  assign is_pre = !cs_ni && {ras_ni, cas_ni, we_ni} == 3'b010;
  assign is_ref = !cs_ni && {ras_ni, cas_ni, we_ni} == 3'b001;
  assign is_mrs = !cs_ni && {ras_ni, cas_ni, we_ni} == 3'b000;
  assign is_bst = !cs_ni && {ras_ni, cas_ni, we_ni} == 3'b110;

  // Edges since each event (CMAX: never, or long ago).
  // Per bank, bank k at [k*CW +: CW].
  logic [4*CW-1:0] since_act_q, since_pre_q, since_wr_q;
  cnt_t since_ref_q, since_mrs_q, since_rd_any_q, since_wr_any_q, since_rst_q;
  logic [3:0] open_q;
  // Power-up: 0 waiting for PRECHARGE ALL, 1 refreshing, 2 running.
  logic [1:0] phase_q;
  logic [1:0] init_refs_q;
  logic       refi_on_q;   // the power-up's second refresh is done
  logic       err_q;

  function automatic cnt_t inc(input cnt_t c);
    inc = (c == CMAX) ? c : c + 1'b1;
  endfunction

  logic [3:0] sel, closing;
  assign sel     = 4'b0001 << ba_i;
  assign closing = is_pre ? (a_i[10] ? 4'b1111 : sel) : 4'b0000;

  logic [16:0] v;
  always_comb begin
    v = '0;
    v[V_CKE] = !cke_i;
    // Power-up order.
    if (is_cmd && since_rst_q < CW'(INIT)) v[V_INIT] = 1'b1;
    unique case (phase_q)
      2'd0: if (is_cmd && !(is_pre && a_i[10])) v[V_INIT] = 1'b1;
      2'd1: if (is_act || is_rd || is_wr || is_bst || (is_mrs && init_refs_q < 2'd2))
              v[V_INIT] = 1'b1;
      default: ;
    endcase
    if (is_mrs && (a_i != MODE_WORD || ba_i != 2'b00)) v[V_MODE] = 1'b1;
    // Bank state.
    if ((is_rd || is_wr) && !open_q[ba_i]) v[V_BANK] = 1'b1;
    if (is_act && open_q[ba_i]) v[V_BANK] = 1'b1;
    if ((is_ref || is_mrs) && open_q != 4'b0000) v[V_BANK] = 1'b1;
    // Timings.
    if ((is_rd || is_wr) && since_act_q[ba_i*CW +: CW] < CW'(TRCD)) v[V_TRCD] = 1'b1;
    if (is_act && since_pre_q[ba_i*CW +: CW] < CW'(TRP)) v[V_TRP] = 1'b1;
    if (is_act && since_act_q[ba_i*CW +: CW] < CW'(TRC)) v[V_TRC] = 1'b1;
    if (is_cmd && since_mrs_q < CW'(TMrdCycles)) v[V_TMRD] = 1'b1;
    if (is_cmd && since_ref_q < CW'(TRFC)) v[V_TRFC] = 1'b1;
    for (int k = 0; k < 4; k++) begin
      if (is_ref && since_pre_q[k*CW +: CW] < CW'(TRP)) v[V_TRP] = 1'b1;
      if (is_act && ba_i != 2'(k) && since_act_q[k*CW +: CW] < CW'(TRRD)) v[V_TRRD] = 1'b1;
      if (closing[k] && open_q[k] && since_act_q[k*CW +: CW] < CW'(TRAS)) v[V_TRAS] = 1'b1;
      if (closing[k] && since_wr_q[k*CW +: CW] < CW'(BL - 1 + TWR)) v[V_TWR] = 1'b1;
      if (open_q[k] && since_act_q[k*CW +: CW] > CW'(TRASMX)) v[V_TRASMAX] = 1'b1;
    end
    if (refi_on_q && !is_ref && since_ref_q >= CW'(TREFI)) v[V_REFI] = 1'b1;
    // The data pins: read data on DQ, write beats driven.
    if (dq_oe_i && since_rd_any_q >= CW'(CasLatency) &&
        since_rd_any_q <= CW'(CasLatency + BL - 1)) v[V_DQ] = 1'b1;
    if (!dq_oe_i && dqm_i != 2'b11 && (is_wr || since_wr_any_q <= CW'(BL - 1)))
      v[V_WBEAT] = 1'b1;
    if (is_bst || ((is_rd || is_wr) && a_i[10])) v[V_UNSUP] = 1'b1;
  end
  assign viol_o = rst_ni ? v : '0;
  assign err_o  = err_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      for (int k = 0; k < 4; k++) begin
        since_act_q[k*CW +: CW] <= CMAX;
        since_pre_q[k*CW +: CW] <= CMAX;
        since_wr_q[k*CW +: CW]  <= CMAX;
      end
      since_ref_q    <= CMAX;
      since_mrs_q    <= CMAX;
      since_rd_any_q <= CMAX;
      since_wr_any_q <= CMAX;
      since_rst_q    <= CW'(1);
      open_q         <= '0;
      phase_q        <= 2'd0;
      init_refs_q    <= 2'd0;
      refi_on_q      <= 1'b0;
      err_q          <= 1'b0;
    end else begin
      for (int k = 0; k < 4; k++) begin
        since_act_q[k*CW +: CW] <= (is_act && sel[k]) ? CW'(1) : inc(since_act_q[k*CW +: CW]);
        since_pre_q[k*CW +: CW] <= closing[k] ? CW'(1) : inc(since_pre_q[k*CW +: CW]);
        since_wr_q[k*CW +: CW]  <= (is_wr && sel[k]) ? CW'(1) : inc(since_wr_q[k*CW +: CW]);
      end
      since_ref_q    <= is_ref ? CW'(1) : inc(since_ref_q);
      since_mrs_q    <= is_mrs ? CW'(1) : inc(since_mrs_q);
      since_rd_any_q <= is_rd ? CW'(1) : inc(since_rd_any_q);
      since_wr_any_q <= is_wr ? CW'(1) : inc(since_wr_any_q);
      since_rst_q    <= inc(since_rst_q);
      open_q         <= (open_q & ~closing) | (is_act ? sel : 4'b0000);
      if (phase_q == 2'd0 && is_pre && a_i[10]) phase_q <= 2'd1;
      if (phase_q == 2'd1 && is_ref && init_refs_q != 2'd3) init_refs_q <= init_refs_q + 2'd1;
      if (phase_q == 2'd1 && is_mrs) phase_q <= 2'd2;
      if (is_ref && init_refs_q != 2'd0) refi_on_q <= 1'b1;
      if (v != '0) err_q <= 1'b1;
    end
  end

`ifdef VRC_ASSERT
  // One message a rule, at the edge that breaks it (always, not always_ff:
  // Icarus warns of system tasks in always_ff).
  always @(posedge clk_i or negedge rst_ni) begin
    if (rst_ni) begin
      assert (!v[V_CKE])     else $error("sdram check: CKE low");
      assert (!v[V_INIT])    else $error("sdram check: command out of the power-up sequence (wait, PRECHARGE ALL, 2 AUTO REFRESH, LOAD MODE)");
      assert (!v[V_MODE])    else $error("sdram check: LOAD MODE word %h bank %0d, expected %h bank 0", a_i, ba_i, MODE_WORD);
      assert (!v[V_TRCD])    else $error("sdram check: bank %0d: tRCD violated (%0d clocks)", ba_i, TRCD);
      assert (!v[V_TRP])     else $error("sdram check: bank %0d: tRP violated (%0d clocks)", ba_i, TRP);
      assert (!v[V_TRAS])    else $error("sdram check: bank %0d: tRAS violated (%0d clocks)", ba_i, TRAS);
      assert (!v[V_TRASMAX]) else $error("sdram check: a row open longer than tRAS max (%0d clocks)", TRASMX);
      assert (!v[V_TRC])     else $error("sdram check: bank %0d: tRC violated (%0d clocks)", ba_i, TRC);
      assert (!v[V_TRRD])    else $error("sdram check: bank %0d: tRRD violated (%0d clocks)", ba_i, TRRD);
      assert (!v[V_TWR])     else $error("sdram check: bank %0d: tWR violated (%0d clocks after the last beat)", ba_i, TWR);
      assert (!v[V_TMRD])    else $error("sdram check: tMRD violated (%0d clocks)", TMrdCycles);
      assert (!v[V_TRFC])    else $error("sdram check: tRFC violated (%0d clocks)", TRFC);
      assert (!v[V_REFI])    else $error("sdram check: no AUTO REFRESH for tREFI (%0d clocks)", TREFI);
      assert (!v[V_BANK])    else $error("sdram check: bank %0d: command in the wrong bank state (open rows %b)", ba_i, open_q);
      assert (!v[V_DQ])      else $error("sdram check: DQ driven while the chip drives read data");
      assert (!v[V_WBEAT])   else $error("sdram check: a write beat with DQ not driven");
      assert (!v[V_UNSUP])   else $error("sdram check: BURST TERMINATE or auto precharge (not modelled)");
    end
  end
`endif
endmodule : vrc_rc_sdram_check
