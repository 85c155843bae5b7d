// SPDX-License-Identifier: MIT
// The SDRAM protocol checker (rtl/raycast/vrc_rc_sdram_check.sv) under Icarus,
// two testbenches (tests/raycast/sdram_check.sh runs both):
//
//   vrc_rc_sdram_check_tb    the checker alone, driven pin by pin: a legal
//                            sequence (power-up, reads, writes, refresh) that
//                            must raise nothing, then one case a rule, each of
//                            which must raise exactly its own rule's bit. So
//                            every rule can fire, and fires alone.
//   vrc_rc_sdram_traffic_tb  the controller (its checker inside, -DVRC_ASSERT)
//                            under seeded random requests, no chip model: only
//                            the RTL checker watches the pins. Passes when it
//                            saw every command kind and no violation;
//                            scripts/mutate.py runs it on controller mutants.
`timescale 1ns / 1ps

module vrc_rc_sdram_check_tb;
  // 7.5 ns, CL 2; power-up, tREFI and tRAS max shortened so the cases are short.
  localparam int Ps = 7500;
  localparam int INIT = 10, TREFI = 80, TRASMX = 40;
  logic clk = 1'b0, rst_n = 1'b0;
  logic cke, cs_n, ras_n, cas_n, we_n, dq_oe;
  logic [1:0] ba, dqm;
  logic [12:0] a;
  logic [16:0] viol, seen;
  logic err;
  vrc_rc_sdram_check #(.ClkPeriodPs(Ps), .CasLatency(2), .InitPs(INIT * Ps),
                       .TRefiPs(TREFI * Ps), .TRasMaxPs(TRASMX * Ps)) u_check (
    .clk_i(clk), .rst_ni(rst_n), .cke_i(cke), .cs_ni(cs_n), .ras_ni(ras_n), .cas_ni(cas_n),
    .we_ni(we_n), .ba_i(ba), .a_i(a), .dqm_i(dqm), .dq_oe_i(dq_oe), .viol_o(viol), .err_o(err));
  always #5 clk = ~clk;  // rising edges at 5, 15, ...

  localparam logic [2:0] NOP = 3'b111, ACT = 3'b011, RD = 3'b101, WR = 3'b100, PRE = 3'b010,
                         REF = 3'b001, MRS = 3'b000, BST = 3'b110;
  localparam logic [12:0] MODE = 13'h023;  // BL 8, sequential, CL 2, burst writes
  int failures = 0;
  int beats = 0;  // write beats still to drive

  // One clock: the pins set between edges, the violations read just before
  // the edge that samples them.
  task automatic clock(input logic [2:0] c, input logic [1:0] b = 2'd0,
                       input logic [12:0] addr = 13'd0, input logic oe = 1'b0);
    {ras_n, cas_n, we_n} = c;
    cs_n = 1'b0;
    ba = b;
    a = addr;
    if (c == WR) beats = 8;
    dq_oe = oe || beats > 0;
    dqm = 2'b00;
    #4;
    seen = seen | viol;
    @(posedge clk);
    if (beats > 0) beats--;
    #1;
  endtask
  task automatic nops(input int n);
    for (int i = 0; i < n; i++) clock(NOP);
  endtask
  // Reset, then the power-up sequence; mode the word loaded (into bank
  // mbank), tail the NOPs after it.
  task automatic power_up(input logic [12:0] mode = MODE, input int tail = 1,
                          input logic [1:0] mbank = 2'd0);
    rst_n = 1'b0;
    cke = 1'b1; cs_n = 1'b1; {ras_n, cas_n, we_n} = NOP; ba = 0; a = 0; dqm = 2'b11; dq_oe = 0;
    beats = 0;
    #20;
    @(negedge clk);
    rst_n = 1'b1;
    #1;
    seen = '0;
    nops(INIT);
    clock(PRE, 0, 13'h400);
    nops(1);           // tRP 2
    clock(REF);
    nops(8);           // tRFC 9
    clock(REF);
    nops(8);
    clock(MRS, mbank, mode);
    nops(tail);        // tMRD 2
  endtask
  task automatic expect_only(input string name, input int bit_i);
    logic [16:0] want;
    nops(3);
    want = (bit_i < 0) ? 17'd0 : (17'd1 << bit_i);
    if (seen !== want) begin
      $display("MISMATCH checker case %s: rules raised %b, expected %b", name, seen, want);
      failures++;
    end else begin
      if (bit_i < 0) $display("  case %-8s raises nothing", name);
      else $display("  case %-8s raises rule %0d alone", name, bit_i);
    end
  endtask

  initial begin
    // Legal: reads, writes, row changes, two banks, refresh.
    power_up();
    clock(ACT, 0, 13'd5); nops(1); clock(RD, 0, 13'd8); nops(1);
    clock(ACT, 1, 13'd6); nops(1); clock(RD, 1, 13'd16); nops(9);  // data on DQ
    clock(PRE, 0); nops(1); clock(ACT, 0, 13'd7); nops(1);
    clock(WR, 0, 13'd24); nops(8);                                  // last beat + tWR
    clock(PRE, 0, 13'h400); nops(1); clock(REF); nops(8); clock(ACT, 2, 13'd1);
    expect_only("legal", -1);
    power_up(); clock(ACT, 0); clock(RD, 0);                        expect_only("tRCD", 3);
    power_up(); clock(ACT, 0); nops(6); clock(PRE, 0); clock(ACT, 0); expect_only("tRP", 4);
    power_up(); clock(ACT, 0); nops(2); clock(PRE, 0);              expect_only("tRAS", 5);
    power_up(); clock(ACT, 0); nops(TRASMX + 1);                    expect_only("tRASmax", 6);
    power_up(); clock(ACT, 0); nops(4); clock(PRE, 0); nops(1); clock(ACT, 0); expect_only("tRC", 7);
    power_up(); clock(ACT, 0); clock(ACT, 1);                       expect_only("tRRD", 8);
    power_up(); clock(ACT, 0); nops(1); clock(WR, 0); nops(7); clock(PRE, 0); expect_only("tWR", 9);
    power_up(MODE, 0); clock(ACT, 0);                              expect_only("tMRD", 10);
    power_up(); clock(REF); nops(3); clock(ACT, 0);                 expect_only("tRFC", 11);
    power_up(); nops(TREFI);                                        expect_only("tREFI", 12);
    power_up(); clock(RD, 2);                                       expect_only("bank", 13);
    power_up(); clock(ACT, 0); nops(7); clock(ACT, 0);              expect_only("bankact", 13);
    power_up(); clock(ACT, 0); nops(1); clock(REF);                 expect_only("bankref", 13);
    power_up(); clock(ACT, 0); nops(1); clock(MRS, 0, MODE);        expect_only("bankmrs", 13);
    // AUTO REFRESH sooner than tRP after a PRECHARGE ALL.
    power_up(); clock(PRE, 0, 13'h400); clock(REF);                 expect_only("refpre", 4);
    power_up(); clock(ACT, 0); nops(1); clock(RD, 0); nops(2); clock(NOP, 0, 0, 1'b1);
    expect_only("DQ", 14);
    // DQ driven on the read burst's last beat (CasLatency + 7 after READ).
    power_up(); clock(ACT, 0); nops(1); clock(RD, 0); nops(8); clock(NOP, 0, 0, 1'b1);
    expect_only("DQlast", 14);
    power_up(); clock(ACT, 0); nops(1); clock(WR, 0); beats = 0; nops(1); expect_only("wbeat", 15);
    power_up(); clock(ACT, 0); nops(1); clock(RD, 0, 13'h400);      expect_only("autopre", 16);
    power_up(); clock(BST);                                         expect_only("BST", 16);
    power_up(); cke = 1'b0; nops(1); cke = 1'b1;                    expect_only("CKE", 0);
    power_up(13'h033, 1);                                       expect_only("mode", 2);
    power_up(MODE, 1, 2'd1);                                    expect_only("modebank", 2);
    // Out of order: a command in the wait, and LOAD MODE before the refreshes.
    rst_n = 1'b0; cke = 1; cs_n = 1; dqm = 2'b11; #20; @(negedge clk); rst_n = 1'b1; #1; seen = '0;
    nops(3); clock(PRE, 0, 13'h400);                                expect_only("wait", 1);
    rst_n = 1'b0; #20; @(negedge clk); rst_n = 1'b1; #1; seen = '0;
    nops(INIT); clock(PRE, 0, 13'h400); nops(1); clock(MRS, 0, MODE); expect_only("order", 1);
    if (failures == 0) $display("sdram checker: every rule fires alone, the legal sequence raises none");
    $finish;
  end
endmodule : vrc_rc_sdram_check_tb

// The controller under random requests, only its RTL checker on the pins.
module vrc_rc_sdram_traffic_tb;
  logic clk = 1'b0, rst_n = 1'b0;
  logic req_valid, req_ready, req_write, rd_valid, init_done, busy, proto_err;
  logic [23:0] req_addr;
  logic [127:0] req_wdata, rd_data;
  logic [3:0] req_tag, rd_tag;
  logic cke, cs_n, ras_n, cas_n, we_n, dq_oe;
  logic [1:0] ba, dqm;
  logic [12:0] a;
  logic [15:0] dq_o, dq_i;
  vrc_rc_sdram u_dut (
    .clk_i(clk), .rst_ni(rst_n), .req_valid_i(req_valid), .req_ready_o(req_ready),
    .req_write_i(req_write), .req_addr_i(req_addr), .req_wdata_i(req_wdata), .req_tag_i(req_tag),
    .rd_valid_o(rd_valid), .rd_data_o(rd_data), .rd_tag_o(rd_tag), .init_done_o(init_done),
    .busy_o(busy), .proto_err_o(proto_err), .proto_err_clr_i(1'b0),
    .sdram_cke_o(cke), .sdram_cs_no(cs_n), .sdram_ras_no(ras_n), .sdram_cas_no(cas_n),
    .sdram_we_no(we_n), .sdram_ba_o(ba), .sdram_a_o(a), .sdram_dqm_o(dqm), .sdram_dq_o(dq_o),
    .sdram_dq_oe_o(dq_oe), .sdram_dq_i(dq_i));
  always #5 clk = ~clk;

  int seed = 1, cycles = 40000, taken = 0;
  int n_act = 0, n_rd = 0, n_wr = 0, n_pre = 0, n_ref = 0;
  logic [12:0] rows [4];
  initial begin
    if (!$value$plusargs("seed=%d", seed)) seed = 1;
    if (!$value$plusargs("cycles=%d", cycles)) cycles = 40000;
    $display("sdram traffic: seed %0d (+seed=N replays), %0d clocks", seed, cycles);
    rows[0] = 13'($urandom(seed));
    for (int k = 0; k < 4; k++) rows[k] = 13'($urandom);
    req_valid = 0; req_write = 0; req_addr = 0; req_wdata = 0; req_tag = 0; dq_i = 0;
    #22 rst_n = 1'b1;
  end
  // Requests: a few rows a bank (hits, misses, bank changes), reads and writes.
  always @(posedge clk) begin
    if (rst_n) begin
      if (req_valid && req_ready) taken++;
      if (!req_valid || req_ready) begin
        req_valid <= ($urandom % 4) != 0;
        req_write <= $urandom % 2;
        req_addr  <= {rows[$urandom % 4] ^ 13'($urandom % 3), 2'($urandom), 6'($urandom), 3'b000};
        req_wdata <= {4{$urandom}};
        req_tag   <= 4'($urandom);
      end
      dq_i <= 16'($urandom);
      if (!cs_n) begin
        case ({ras_n, cas_n, we_n})
          3'b011: n_act++;
          3'b101: n_rd++;
          3'b100: n_wr++;
          3'b010: n_pre++;
          3'b001: n_ref++;
          default: ;
        endcase
      end
    end
  end
  initial begin
    repeat (cycles) @(posedge clk);
    $display("sdram traffic: %0d requests, commands ACT %0d READ %0d WRITE %0d PRE %0d REF %0d",
             taken, n_act, n_rd, n_wr, n_pre, n_ref);
    if (u_dut.u_check.err_o) $display("MISMATCH sdram traffic: the checker saw a violation");
    else if (n_act == 0 || n_rd == 0 || n_wr == 0 || n_pre == 0 || n_ref < 3)
      $display("MISMATCH sdram traffic: some command never issued (the check would be vacuous)");
    else $display("sdram traffic: the checker saw no violation");
    $finish;
  end
endmodule : vrc_rc_sdram_traffic_tb
