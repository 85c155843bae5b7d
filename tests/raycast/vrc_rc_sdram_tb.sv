// SPDX-License-Identifier: MIT
// The SDRAM controller under Icarus, replaying the vectors that the
// Verilated controller produced against the chip model and its checker
// (tests/raycast/sdram_vectors.cc): each clock's inputs in, every output
// compared after the edge; the first difference stops the run.
`timescale 1ns / 1ps
module vrc_rc_sdram_tb;
  logic         clk_i = 1'b0, rst_ni = 1'b1;
  logic         req_valid_i = 1'b0, req_write_i = 1'b0, proto_err_clr_i = 1'b0;
  logic [23:0]  req_addr_i = '0;
  logic [127:0] req_wdata_i = '0;
  logic [3:0]   req_tag_i = '0;
  logic [15:0]  sdram_dq_i = 16'h5a5a;
  logic         req_ready_o, rd_valid_o, init_done_o, busy_o, proto_err_o;
  logic [127:0] rd_data_o;
  logic [3:0]   rd_tag_o;
  logic         sdram_cke_o, sdram_cs_no, sdram_ras_no, sdram_cas_no, sdram_we_no;
  logic [1:0]   sdram_ba_o, sdram_dqm_o;
  logic [12:0]  sdram_a_o;
  logic [15:0]  sdram_dq_o;
  logic         sdram_dq_oe_o;

  vrc_rc_sdram u_dut (
    .clk_i, .rst_ni, .req_valid_i, .req_ready_o, .req_write_i, .req_addr_i, .req_wdata_i,
    .req_tag_i, .rd_valid_o, .rd_data_o, .rd_tag_o, .init_done_o, .busy_o, .proto_err_o,
    .proto_err_clr_i, .sdram_cke_o, .sdram_cs_no, .sdram_ras_no, .sdram_cas_no, .sdram_we_no,
    .sdram_ba_o, .sdram_a_o, .sdram_dqm_o, .sdram_dq_o, .sdram_dq_oe_o, .sdram_dq_i
  );

  // One line: the inputs, then the outputs after the edge.
  logic         i_rst, i_valid, i_write, i_clr;
  logic [23:0]  i_addr;
  logic [127:0] i_wdata, e_data;
  logic [3:0]   i_tag, e_tag;
  logic [15:0]  i_dq, e_dq;
  logic         e_ready, e_rvalid, e_init, e_busy, e_perr, e_dqoe;
  logic [4:0]   e_cmd;  // CKE, CS#, RAS#, CAS#, WE#
  logic [1:0]   e_ba, e_dqm;
  logic [12:0]  e_a;
  integer       fd, n, line, rvalids, done;
  string        path;

  task automatic clock;
    #5 clk_i = 1'b1;
    #5 clk_i = 1'b0;
  endtask

  initial begin
    if (!$value$plusargs("vectors=%s", path)) begin
      $display("ERROR: no +vectors=FILE");
      $finish;
    end
    fd = $fopen(path, "r");
    if (fd == 0) begin
      $display("ERROR: %s: cannot open", path);
      $finish;
    end
    // The reset the C++ harness applies before its first traced clock.
    #1 rst_ni = 1'b0;
    repeat (4) clock();
    rst_ni = 1'b1;
    line = 0;
    rvalids = 0;
    done = 0;
    while (!$feof(fd) && done == 0) begin
      n = $fscanf(fd, "%h %h %h %h %h %h %h %h %h %h %h %h %h %h %h %h %h %h %h %h %h\n",
                  i_rst, i_valid, i_write, i_addr, i_wdata, i_tag, i_clr, i_dq,
                  e_ready, e_rvalid, e_data, e_tag, e_init, e_busy, e_perr, e_cmd, e_ba, e_a,
                  e_dqm, e_dq, e_dqoe);
      if (n != 21) begin
        if (n > 0) $display("ERROR: line %0d: %0d fields", line + 1, n);
        done = 1;
      end else begin
        line = line + 1;
        rst_ni = i_rst;
        req_valid_i = i_valid;
        req_write_i = i_write;
        req_addr_i = i_addr;
        req_wdata_i = i_wdata;
        req_tag_i = i_tag;
        proto_err_clr_i = i_clr;
        sdram_dq_i = i_dq;
        clock();
        if (rd_valid_o) rvalids = rvalids + 1;
        if (req_ready_o !== e_ready || rd_valid_o !== e_rvalid || rd_data_o !== e_data ||
            rd_tag_o !== e_tag || init_done_o !== e_init || busy_o !== e_busy ||
            proto_err_o !== e_perr ||
            {sdram_cke_o, sdram_cs_no, sdram_ras_no, sdram_cas_no, sdram_we_no} !== e_cmd ||
            sdram_ba_o !== e_ba || sdram_a_o !== e_a || sdram_dqm_o !== e_dqm ||
            sdram_dq_o !== e_dq || sdram_dq_oe_o !== e_dqoe) begin
          $display("MISMATCH at clock %0d: ready %b/%b rvalid %b/%b tag %h/%h cmd %b%b%b%b%b/%b ba %h/%h a %h/%h dq %h/%h oe %b/%b busy %b/%b",
                   line, req_ready_o, e_ready, rd_valid_o, e_rvalid, rd_tag_o, e_tag,
                   sdram_cke_o, sdram_cs_no, sdram_ras_no, sdram_cas_no, sdram_we_no, e_cmd,
                   sdram_ba_o, e_ba, sdram_a_o, e_a, sdram_dq_o, e_dq, sdram_dq_oe_o, e_dqoe,
                   busy_o, e_busy);
          $finish;
        end
      end
    end
    $fclose(fd);
    if (line < 1000) $display("ERROR: only %0d clocks of vectors", line);
    else $display("sdram controller agrees: %0d clocks, %0d reads returned", line, rvalids);
    $finish;
  end
endmodule
