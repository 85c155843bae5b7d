// SPDX-License-Identifier: MIT
// The Icarus half of the ray-casting core's cross-simulation
// (scripts/rc_cross_sim.sh): the whole core, vrc_rc_top with its SDRAM
// controller, between behavioural models of the board's SDRAM and SRAM,
// replays the bus accesses the Verilated board made for one frame
// (tests/cross_sim/rc_xsim_record.cc) and compares every read with the
// word Verilator's core answered: the IDs, the STATUS polls, WAIT, the
// image words, the counters; and the clock count at the end. The reset is
// sim::BoardRc's: two clocks low, one high, STATUS polled until INIT_DONE.
// One clock of the C++ board is one clock here: inputs change while the
// clock is low, a transfer ends at the first rising edge that sees ready.
//
// The SDRAM model (vrc_rc_tb_sdram below) is the MT48LC16M16A2 as the
// controller uses it: ACTIVE opens a row, READ returns a burst of 8 words
// from CasLatency edges on (DQM's read latency 2), WRITE takes 8 beats from
// its own edge on, a word never written reads 0, DQ floats as 16'h5a5a
// (sim/sdram/sdram_pins.h kSdramFloatingDq). Timing is the RTL checker's
// business (rtl/raycast/vrc_rc_sdram_check.sv, on under VRC_ASSERT). The
// SRAM is sim/sram_pins.h's: after each rising edge a write when CE# and
// WE# are low, else with OE# low the addressed word on the data-in pins,
// which hold their value otherwise; every word starts at 0.
//
// Plusargs: +vectors=FILE. Prints "rc top agrees: N reads ..." or the first
// MISMATCH, where the replay stops.
`timescale 1ns / 1ps

module vrc_rc_tb_sdram #(
  parameter int CasLatency = 2,
  parameter int Words      = 1 << 16  // the words modelled, from address 0
) (
  input  logic        clk_i,
  input  logic        cke_i,
  input  logic        cs_ni,
  input  logic        ras_ni,
  input  logic        cas_ni,
  input  logic        we_ni,
  input  logic [1:0]  ba_i,
  input  logic [12:0] a_i,
  input  logic [1:0]  dqm_i,
  input  logic [15:0] dq_i,
  input  logic        dq_oe_i,
  output logic [15:0] dq_o
);
  logic [15:0] mem [Words + 64];
  logic [12:0] row [4];
  // The read bursts (the latest and the one before) and the write burst:
  // bank, row, first column, the edges [first, first + 8) that carry data.
  int rd_bank [2], rd_row [2], rd_col [2], rd_first [2];
  int wr_bank, wr_row, wr_col, wr_first;
  int edge_n;
  logic [1:0] dqm_hist [2];
  logic        drive;
  logic [15:0] dq_q;

  initial begin
    for (int i = 0; i < Words + 64; i++) mem[i] = 16'd0;
    for (int k = 0; k < 2; k++) begin
      rd_first[k] = -100;
      rd_bank[k] = 0;
      rd_row[k] = 0;
      rd_col[k] = 0;
    end
    wr_first = -100;
    wr_bank = 0;
    wr_row = 0;
    wr_col = 0;
    edge_n = -1;
    dqm_hist[0] = 2'b11;
    dqm_hist[1] = 2'b11;
    drive = 1'b0;
    dq_q = 16'd0;
  end

  // Bank, row, column to the controller's address (column 8:0, bank 10:9,
  // row 23:11; docs/SDRAM.md), which must lie in the words modelled.
  // The last 64 words of the chip (an upload past the SDRAM's end ends
  // there) follow the first Words.
  function automatic int word(input int b, r, c);
    int w;
    w = (r << 11) | (b << 9) | c;
    if (w >= (1 << 24) - 64) return Words + (w & 63);
    if (w >= Words) $fatal(1, "rc top tb: SDRAM word 0x%06h beyond the model's %0d", w, Words);
    return w;
  endfunction

  always @(posedge clk_i) begin : chip
    int e, k, w;
    logic found;
    edge_n = edge_n + 1;
    e = edge_n;
    if (!cs_ni && cke_i) begin
      unique case ({ras_ni, cas_ni, we_ni})
        3'b011: row[ba_i] = a_i;                       // ACTIVE
        3'b101: begin                                  // READ
          rd_bank[1] = rd_bank[0];
          rd_row[1] = rd_row[0];
          rd_col[1] = rd_col[0];
          rd_first[1] = rd_first[0];
          rd_bank[0] = ba_i;
          rd_row[0] = row[ba_i];
          rd_col[0] = a_i[8:0];
          rd_first[0] = e + CasLatency;
        end
        3'b100: begin                                  // WRITE
          wr_bank = ba_i;
          wr_row = row[ba_i];
          wr_col = a_i[8:0];
          wr_first = e;
        end
        default: ;
      endcase
    end
    // A write beat at this edge (sequential burst of 8 within its column block).
    if (e >= wr_first && e < wr_first + 8 && dqm_i != 2'b11) begin
      if (!dq_oe_i) $fatal(1, "rc top tb: SDRAM write beat with DQ not driven");
      w = word(wr_bank, wr_row, (wr_col & ~7) | ((wr_col + e - wr_first) & 7));
      if (!dqm_i[0]) mem[w][7:0] = dq_i[7:0];
      if (!dqm_i[1]) mem[w][15:8] = dq_i[15:8];
    end
    dqm_hist[1] = dqm_hist[0];
    dqm_hist[0] = dqm_i;
    // What the chip drives until the next edge: the read word of edge e + 1.
    found = 1'b0;
    for (k = 0; k < 2; k++) begin
      if (!found && e + 1 >= rd_first[k] && e + 1 < rd_first[k] + 8 && dqm_hist[1] != 2'b11) begin
        found = 1'b1;
        w = word(rd_bank[k], rd_row[k], (rd_col[k] & ~7) | ((rd_col[k] + e + 1 - rd_first[k]) & 7));
        dq_q <= mem[w] & {{8{!dqm_hist[1][1]}}, {8{!dqm_hist[1][0]}}};
      end
    end
    drive <= found;
    if (found && dq_oe_i) $fatal(1, "rc top tb: DQ driven by the controller and the chip");
  end
  assign dq_o = drive ? dq_q : 16'h5a5a;
endmodule : vrc_rc_tb_sdram

module vrc_rc_top_tb;
  localparam int AccWidth = 12;
  localparam int TIMEOUT  = 1 << 30;
  logic        clk, rst_n = 1'b1;
  logic [19:0] bus_addr = '0;
  logic [31:0] bus_wdata = '0, bus_rdata;
  logic        bus_we = 1'b0, bus_re = 1'b0, bus_ready;
  logic [16:0] a_addr, b_addr;
  logic        a_ce_n, a_oe_n, a_we_n, a_dq_oe, b_ce_n, b_oe_n, b_we_n, b_dq_oe;
  logic [15:0] a_dq_o, b_dq_o, a_dq_i = 16'd0, b_dq_i = 16'd0;
  logic        cke, cs_n, ras_n, cas_n, we_n, sd_dq_oe;
  logic [1:0]  ba, dqm;
  logic [12:0] sd_a;
  logic [15:0] sd_dq_o, sd_dq_i;

  // The core's test ports: no fault (tied off), the probes left unread.
  logic                  probe_take;
  logic [15:0]           probe_pix;
  logic [31:0]           probe_entry;
  logic [4*AccWidth-1:0] probe_acc;
  vrc_rc_top #(.AccWidth(AccWidth)) u_dut (
    .clk_i(clk), .rst_ni(rst_n), .bus_addr_i(bus_addr), .bus_wdata_i(bus_wdata),
    .bus_we_i(bus_we), .bus_re_i(bus_re), .bus_rdata_o(bus_rdata), .bus_ready_o(bus_ready),
    .sram_a_addr_o(a_addr), .sram_a_ce_no(a_ce_n), .sram_a_oe_no(a_oe_n),
    .sram_a_we_no(a_we_n), .sram_a_dq_o(a_dq_o), .sram_a_dq_oe_o(a_dq_oe),
    .sram_a_dq_i(a_dq_i), .sram_b_addr_o(b_addr), .sram_b_ce_no(b_ce_n),
    .sram_b_oe_no(b_oe_n), .sram_b_we_no(b_we_n), .sram_b_dq_o(b_dq_o),
    .sram_b_dq_oe_o(b_dq_oe), .sram_b_dq_i(b_dq_i), .sdram_cke_o(cke), .sdram_cs_no(cs_n),
    .sdram_ras_no(ras_n), .sdram_cas_no(cas_n), .sdram_we_no(we_n), .sdram_ba_o(ba),
    .sdram_a_o(sd_a), .sdram_dqm_o(dqm), .sdram_dq_o(sd_dq_o), .sdram_dq_oe_o(sd_dq_oe),
    .sdram_dq_i(sd_dq_i), .fault_reg_i(4'd0), .fault_kind_i(2'd0), .fault_bit_i(8'd0),
    .probe_take_o(probe_take), .probe_pix_o(probe_pix), .probe_entry_o(probe_entry),
    .probe_acc_o(probe_acc));

  vrc_rc_tb_sdram u_sdram (
    .clk_i(clk), .cke_i(cke), .cs_ni(cs_n), .ras_ni(ras_n), .cas_ni(cas_n), .we_ni(we_n),
    .ba_i(ba), .a_i(sd_a), .dqm_i(dqm), .dq_i(sd_dq_o), .dq_oe_i(sd_dq_oe), .dq_o(sd_dq_i));

  // The SRAM banks (sim/sram_pins.h): answered after each rising edge.
  logic [15:0] bank_a [131072];
  logic [15:0] bank_b [131072];
  initial begin
    for (int i = 0; i < 131072; i++) begin
      bank_a[i] = 16'd0;
      bank_b[i] = 16'd0;
    end
  end
  always @(posedge clk) begin
    #1;
    if (!a_ce_n) begin
      if (!a_we_n) begin
        if (a_dq_oe) bank_a[a_addr] = a_dq_o;
      end else if (!a_oe_n) begin
        a_dq_i = bank_a[a_addr];
      end
    end
    if (!b_ce_n) begin
      if (!b_we_n) begin
        if (b_dq_oe) bank_b[b_addr] = b_dq_o;
      end else if (!b_oe_n) begin
        b_dq_i = bank_b[b_addr];
      end
    end
  end

  initial clk = 1'b0;
  always #5 clk = ~clk;
  longint clocks = 0;
  always @(posedge clk) clocks <= clocks + 1;

  // Bus transfers as sim::BoardRc makes them (vrc_tb_board.svh's tasks, with
  // the data read at the edge): inputs set after a falling edge, held until
  // a rising edge sees ready.
  task automatic bus_write(input logic [19:0] addr, input logic [31:0] data);
    int waited;
    logic ready;
    bus_addr  = addr;
    bus_wdata = data;
    bus_we    = 1'b1;
    waited    = 0;
    do begin
      @(posedge clk);
      ready = bus_ready;
      @(negedge clk);
      waited++;
      if (waited > TIMEOUT) $fatal(1, "rc top tb: write 0x%05h never became ready", addr);
    end while (!ready);
    bus_we = 1'b0;
  endtask

  task automatic bus_read(input logic [19:0] addr, output logic [31:0] data);
    int waited;
    logic ready;
    bus_addr = addr;
    bus_re   = 1'b1;
    waited   = 0;
    do begin
      @(posedge clk);
      ready = bus_ready;
      data  = bus_rdata;
      @(negedge clk);
      waited++;
      if (waited > TIMEOUT) $fatal(1, "rc top tb: read 0x%05h never became ready", addr);
    end while (!ready);
    bus_re = 1'b0;
  endtask

  string  path;
  integer fd, n, line, reads, image_reads, writes, errors;
  logic [31:0] addr, data, got;
  longint cycles_want;
  byte    kind;
  logic   eof;

  initial begin
    if (!$value$plusargs("vectors=%s", path)) $fatal(1, "rc top tb: no +vectors=FILE");
    fd = $fopen(path, "r");
    if (fd == 0) $fatal(1, "rc top tb: %s: cannot open", path);
    // sim::BoardRc::Reset: two clocks in reset, one out, then STATUS until INIT_DONE.
    rst_n = 1'b0;
    repeat (2) begin
      @(posedge clk);
      @(negedge clk);
    end
    rst_n = 1'b1;
    @(posedge clk);
    @(negedge clk);
    do bus_read(20'(4 * vrc_rc_pkg::RC_REG_STATUS), got);
    while (!got[vrc_rc_pkg::RC_STATUS_INIT_DONE]);
    $display("rc top tb: SDRAM up after %0d clocks", clocks);
    line = 0;
    reads = 0;
    image_reads = 0;
    writes = 0;
    errors = 0;
    cycles_want = -1;
    eof = 1'b0;
    while (!eof) begin
      n = $fscanf(fd, " %c", kind);
      if (n != 1) begin
        eof = 1'b1;
      end else if (kind == "W") begin
        line++;
        n = $fscanf(fd, " %h %h", addr, data);
        if (n != 2) $fatal(1, "rc top tb: %s:%0d: bad W line", path, line);
        bus_write(addr[19:0], data);
        writes++;
      end else if (kind == "R") begin
        line++;
        n = $fscanf(fd, " %h %h", addr, data);
        if (n != 2) $fatal(1, "rc top tb: %s:%0d: bad R line", path, line);
        bus_read(addr[19:0], got);
        reads++;
        if (addr[19:18] == 2'b11) image_reads++;
        // The first difference ends the replay (what follows it would differ too).
        if (got !== data) begin
          errors++;
          $display("MISMATCH %s:%0d: read 0x%05h gave %08h under Icarus, %08h under Verilator (clock %0d)",
                   path, line, addr[19:0], got, data, clocks);
          eof = 1'b1;
        end
      end else if (kind == "E") begin
        line++;
        n = $fscanf(fd, " %d", cycles_want);
        if (n != 1) $fatal(1, "rc top tb: %s:%0d: bad E line", path, line);
      end else begin
        $fatal(1, "rc top tb: %s:%0d: unknown line kind '%c'", path, line, kind);
      end
    end
    if (errors != 0) begin
      // (reported above)
    end else if (cycles_want < 0) begin
      errors++;
      $display("MISMATCH %s: no E line (the recording is cut short)", path);
    end else if (clocks != cycles_want) begin
      errors++;
      $display("MISMATCH clocks: %0d under Icarus, %0d under Verilator", clocks, cycles_want);
    end
    $display("rc top tb: %0d writes, %0d reads (%0d of the image), %0d clocks, %0d mismatches",
             writes, reads, image_reads, clocks, errors);
    if (errors == 0 && image_reads > 0)
      $display("rc top agrees: %0d reads, %0d image words, %0d clocks bit for bit", reads,
               image_reads, clocks);
    $finish;
  end
endmodule : vrc_rc_top_tb
