// SPDX-License-Identifier: MIT
// The improved core's shading stage and MIP modes under Icarus Verilog, in
// SystemVerilog alone: vrc_imp_top on its local bus with the board's SRAM
// (vrc_tb_board.svh), driven as docs/BOARD.md says, against the contract's
// "The shaded sample" and "MIP and MinIP" anchors (docs/DATAPATH.md), the
// numbers copied here by hand. Per width and rounding: four passes of one
// ray of 1, 2, 3, 4 shaded samples give the table's "after 1..4" rows (the
// reflectance map from bank B and its zero entry from REFL_ZERO, the
// gradient-opacity table with a write above 128 clamped); a MIP and a MinIP
// ray, sent shaded with shading on (which must not apply), give the MIP
// rows and their m; three rays in one pass share bank B between the pixel
// writer and the reflectance reads; plain voxels with shading on give the
// worked example (B = 12 trunc), and each table alone its sample (numbers
// worked out by hand from the formulas, B = 12 trunc). Prints "imp shading agrees: N checks" or stops at the
// first MISMATCH ($fatal). scripts/cross_sim.sh runs it at B = 8, 12, 16.
//
//   iverilog -g2012 -DVRC_ASSERT -I tests/cross_sim -P vrc_imp_shade_tb.AccWidth=B \
//     -s vrc_imp_shade_tb -o s.vvp $(files of rtl/improved/vrc_imp_files.f) tests/cross_sim/vrc_imp_shade_tb.sv
module vrc_imp_shade_tb #(
  parameter int AccWidth = 12
);
  localparam logic [19:0] REG_CTRL      = 20'h00004;
  localparam logic [19:0] REG_STATUS    = 20'h00008;
  localparam logic [19:0] REG_START     = 20'h0000c;
  localparam logic [19:0] REG_RAY_LEN   = 20'h00010;
  localparam logic [19:0] REG_VOXEL1    = 20'h00028;
  localparam logic [19:0] REG_SHADE     = 20'h0002c;
  localparam logic [19:0] REG_MODE      = 20'h00030;
  localparam logic [19:0] REG_GOPAC     = 20'h00034;
  localparam logic [19:0] REG_REFL_ZERO = 20'h00038;
  localparam logic [19:0] FIFO          = 20'h40000;
  localparam logic [19:0] FIFO_SHADED   = 20'h60000;
  localparam logic [19:0] WINDOW_A      = 20'h80000;
  localparam logic [19:0] WINDOW_B      = 20'hc0000;
  localparam logic [19:0] WINDOW_REFL   = 20'hf8000;
  localparam int          TIMEOUT       = 1000;
  localparam int          W = AccWidth == 8 ? 0 : AccWidth == 12 ? 1 : 2;

  logic        clk, rst_n;
  logic [19:0] bus_addr;
  logic [31:0] bus_wdata, bus_rdata;
  logic        bus_we, bus_re, bus_ready;
  logic [16:0] a_addr, b_addr;
  logic        a_ce_n, a_oe_n, a_we_n, a_dq_oe, b_ce_n, b_oe_n, b_we_n, b_dq_oe;
  logic [15:0] a_dq_o, a_dq_i, b_dq_o, b_dq_i;

  vrc_imp_top #(
    .AccWidth(AccWidth)
  ) u_dut (
`include "vrc_tb_pins.svh"
  );

`include "vrc_tb_board.svh"

  // The four samples: value, direction index, magnitude index. Their
  // entries, reflectance entries and Fg are the anchor table's.
  logic [15:0] val[4], dir[4];
  logic [7:0]  mag[4];
  initial begin
    val[0] = 16'd10;  dir[0] = 16'd100;   mag[0] = 8'd0;   // 102, 0, Fg 128
    val[1] = 16'd20;  dir[1] = 16'd101;   mag[1] = 8'd5;   // 141, 40, Fg 96
    val[2] = 16'd30;  dir[2] = 16'd300;   mag[2] = 8'd7;   // 26, 0, Fg 128
    val[3] = 16'd40;  dir[3] = 16'd16384; mag[3] = 8'd9;   // REFL_ZERO 128, 0; Fg 255 -> 128
  end

  // want[w][round][k] = {A, Cr, Cg, Cb} after k + 1 samples.
  logic [63:0] want[3][2][4];
  initial begin
    want[0][0][0] = {16'd64, 16'd101, 16'd51, 16'd0};
    want[0][0][1] = {16'd101, 16'd174, 16'd105, 16'd38};
    want[0][0][2] = {16'd127, 16'd184, 16'd115, 16'd48};
    want[0][0][3] = {16'd127, 16'd184, 16'd115, 16'd48};
    want[0][1][0] = {16'd64, 16'd102, 16'd51, 16'd0};
    want[0][1][1] = {16'd102, 16'd178, 16'd107, 16'd40};
    want[0][1][2] = {16'd128, 16'd189, 16'd118, 16'd51};
    want[0][1][3] = {16'd128, 16'd189, 16'd118, 16'd51};
    want[1][0][0] = {16'd1024, 16'd1624, 16'd816, 16'd0};
    want[1][0][1] = {16'd1624, 16'd2819, 16'd1701, 16'd628};
    want[1][0][2] = {16'd2044, 16'd2986, 16'd1868, 16'd795};
    want[1][0][3] = {16'd2044, 16'd2986, 16'd1868, 16'd795};
    want[1][1][0] = {16'd1024, 16'd1624, 16'd816, 16'd0};
    want[1][1][1] = {16'd1624, 16'd2819, 16'd1707, 16'd633};
    want[1][1][2] = {16'd2045, 16'd2990, 16'd1878, 16'd804};
    want[1][1][3] = {16'd2045, 16'd2990, 16'd1878, 16'd804};
    want[2][0][0] = {16'd16384, 16'd25984, 16'd13056, 16'd0};
    want[2][0][1] = {16'd25984, 16'd45109, 16'd27231, 16'd10050};
    want[2][0][2] = {16'd32715, 16'd47790, 16'd29912, 16'd12731};
    want[2][0][3] = {16'd32716, 16'd47790, 16'd29912, 16'd12731};
    want[2][1][0] = {16'd16384, 16'd25984, 16'd13056, 16'd0};
    want[2][1][1] = {16'd25984, 16'd45109, 16'd27306, 16'd10125};
    want[2][1][2] = {16'd32715, 16'd47843, 16'd30040, 16'd12859};
    want[2][1][3] = {16'd32716, 16'd47843, 16'd30040, 16'd12859};
  end

  // mip[w][round][0]: m -> (100, 200, 100, 50); [1]: m -> (3, 10, 20, 30).
  logic [63:0] mip[3][2][2];
  initial begin
    mip[0][0][0] = {16'd100, 16'd156, 16'd78, 16'd39};
    mip[0][0][1] = {16'd3, 16'd0, 16'd0, 16'd0};
    mip[0][1][0] = {16'd100, 16'd156, 16'd78, 16'd39};
    mip[0][1][1] = {16'd3, 16'd0, 16'd0, 16'd1};
    mip[1][0][0] = {16'd1600, 16'd2500, 16'd1250, 16'd625};
    mip[1][0][1] = {16'd48, 16'd3, 16'd7, 16'd11};
    mip[1][1][0] = {16'd1600, 16'd2500, 16'd1250, 16'd625};
    mip[1][1][1] = {16'd48, 16'd4, 16'd8, 16'd11};
    mip[2][0][0] = {16'd25600, 16'd40000, 16'd20000, 16'd10000};
    mip[2][0][1] = {16'd768, 16'd60, 16'd120, 16'd180};
    mip[2][1][0] = {16'd25600, 16'd40000, 16'd20000, 16'd10000};
    mip[2][1][1] = {16'd768, 16'd60, 16'd120, 16'd180};
  end

  int checks = 0;

  task automatic expect64(input string what, input logic [63:0] got, input logic [63:0] exp);
    if (got !== exp) begin
      $display("MISMATCH B=%0d %s: got A %0d Cr %0d Cg %0d Cb %0d, table A %0d Cr %0d Cg %0d Cb %0d",
               AccWidth, what, got[63:48], got[47:32], got[31:16], got[15:0],
               exp[63:48], exp[47:32], exp[31:16], exp[15:0]);
      $fatal(1, "imp shading mismatch");
    end
    checks++;
  endtask

  task automatic expect32(input string what, input logic [31:0] got, input logic [31:0] exp);
    if (got !== exp) begin
      $display("MISMATCH B=%0d %s: got 0x%08h, expected 0x%08h", AccWidth, what, got, exp);
      $fatal(1, "imp shading mismatch");
    end
    checks++;
  endtask

  task automatic wait_idle();
    logic [31:0] s;
    int n;
    n = 0;
    do begin
      bus_read(REG_STATUS, s);
      n++;
      if (n > TIMEOUT) $fatal(1, "imp shading: the board never became idle");
    end while (s[0]);
  endtask

  // The pixel p image words of a composite pass: {A, Cr, Cg, Cb}.
  task automatic read_pixel(input int p, input bit mip_image, output logic [63:0] acc,
                            output logic [31:0] m_word);
    logic [31:0] rg, ba;
    int base;
    base = mip_image ? 4 * p : 2 * p;
    bus_read(WINDOW_B + 20'(4 * base), rg);
    bus_read(WINDOW_B + 20'(4 * (base + 1)), ba);
    acc = {ba[15:0], rg[31:16], rg[15:0], ba[31:16]};
    m_word = 32'hx;
    if (mip_image) bus_read(WINDOW_B + 20'(4 * (base + 2)), m_word);
  endtask

  task automatic send_shaded(input logic [15:0] v, input logic [15:0] d, input logic [7:0] m);
    bus_write(FIFO_SHADED, {1'b0, d[14:0], v});
    bus_write(FIFO_SHADED + 20'd4, {24'b0, m});
  endtask

  task automatic set_entry(input logic [15:0] v, input logic [31:0] e);
    bus_write(WINDOW_A + 20'(4 * v), e);
  endtask

  logic [63:0] acc;
  logic [31:0] mw;

  initial begin
    rst_n    = 1'b0;
    bus_we   = 1'b0;
    bus_re   = 1'b0;
    bus_addr = '0;
    bus_wdata = '0;
    @(negedge clk);
    @(negedge clk);
    rst_n = 1'b1;
    @(negedge clk);
    // The colour table: the anchor entries, and a few for the MIP rays.
    set_entry(16'd10, {8'd64, 8'd255, 8'd128, 8'd0});
    set_entry(16'd20, {8'd100, 8'd200, 8'd100, 8'd50});
    set_entry(16'd30, {8'd127, 8'd255, 8'd255, 8'd255});
    set_entry(16'd40, {8'd3, 8'd10, 8'd20, 8'd30});
    set_entry(16'd5, {8'd128, 8'd1, 8'd2, 8'd3});
    set_entry(16'd45, {8'd50, 8'd60, 8'd70, 8'd80});
    set_entry(16'd50, {8'd90, 8'd9, 8'd8, 8'd7});
    // The reflectance map: entries 100, 101 (one window word, even entry in
    // the high half) and 300, with 301 a decoy no sample reads.
    bus_write(WINDOW_REFL + 20'(4 * 50), {8'd102, 8'd0, 8'd141, 8'd40});
    bus_write(WINDOW_REFL + 20'(4 * 150), {8'd26, 8'd0, 8'd255, 8'd255});
    bus_write(REG_REFL_ZERO, 32'h0000_1234);
    bus_write(REG_REFL_ZERO, 32'h0000_8000);
    // The gradient-opacity table: every M 128 but M = 5 (96) and 6 (97);
    // M = 9 is written 255, which the table stores as 128.
    for (int m = 0; m < 256; m++) begin
      bus_write(REG_GOPAC, {16'b0, 8'(m), m == 5 ? 8'd96 : m == 6 ? 8'd97 :
                                          m == 9 ? 8'd255 : 8'd128});
    end
    bus_write(REG_SHADE, 32'd3);
    for (int rnd = 0; rnd < 2; rnd++) begin
      bus_write(REG_CTRL, 32'(rnd));
      for (int k = 0; k < 4; k++) begin
        bus_write(REG_RAY_LEN, 32'(k + 1));
        bus_write(REG_START, 32'd0);
        for (int s = 0; s <= k; s++) send_shaded(val[s], dir[s], mag[s]);
        wait_idle();
        read_pixel(0, 1'b0, acc, mw);
        expect64($sformatf("%s, after %0d shaded samples", rnd ? "nearest" : "trunc", k + 1),
                 acc, want[W][rnd][k]);
      end
      // Three rays of samples 1, 2 in one pass: the pixel writer shares
      // bank B with the next ray's reflectance reads.
      bus_write(REG_RAY_LEN, 32'd2);
      bus_write(REG_START, 32'd0);
      for (int r = 0; r < 3; r++) begin
        send_shaded(val[0], dir[0], mag[0]);
        send_shaded(val[1], dir[1], mag[1]);
      end
      wait_idle();
      for (int r = 0; r < 3; r++) begin
        read_pixel(r, 1'b0, acc, mw);
        expect64($sformatf("%s, ray %0d of three of samples 1, 2", rnd ? "nearest" : "trunc", r),
                 acc, want[W][rnd][1]);
      end
      // MIP of 10, 20, 5 (m = 20) and MinIP of 50, 40, 45 (m = 40), as two
      // rays of one pass each, sent shaded with shading on: it must not apply.
      bus_write(REG_RAY_LEN, 32'd3);
      for (int mode = 1; mode <= 2; mode++) begin
        bus_write(REG_MODE, 32'(mode));
        bus_write(REG_START, 32'd1);
        send_shaded(16'd10, 16'd100, 8'd5);
        send_shaded(16'd20, 16'd101, 8'd5);
        send_shaded(16'd5, 16'd300, 8'd5);
        send_shaded(16'd50, 16'd101, 8'd5);
        send_shaded(16'd40, 16'd101, 8'd5);
        send_shaded(16'd45, 16'd101, 8'd5);
        wait_idle();
        read_pixel(1, 1'b1, acc, mw);
        expect64($sformatf("%s %s, m -> 100, 200, 100, 50", mode == 1 ? "MIP" : "MinIP",
                           rnd ? "nearest" : "trunc"), acc, mode == 1 ? mip[W][rnd][0] : acc);
        if (mode == 1) expect32("MIP m of 10, 20, 5", mw, {16'd20, 16'd0});
        read_pixel(2, 1'b1, acc, mw);
        if (mode == 2) begin
          expect64($sformatf("MinIP %s, m -> 3, 10, 20, 30", rnd ? "nearest" : "trunc"), acc,
                   mip[W][rnd][1]);
          expect32("MinIP m of 50, 40, 45", mw, {16'd40, 16'd0});
        end else begin
          expect32("MIP m of 50, 40, 45", mw, {16'd50, 16'd0});
        end
      end
      bus_write(REG_MODE, 32'd0);
    end
    // Each table alone (B = 12, trunc; the shaded sample's formulas applied
    // by hand to sample 2, 100, 200, 100, 50 with Fd 141, Fs 40, Fg 96):
    // the reflectance map only gives 100, 255, 189, 134; the
    // gradient-opacity table only 75, 200, 100, 50.
    if (AccWidth == 12) begin
      bus_write(REG_CTRL, 32'd0);
      bus_write(REG_RAY_LEN, 32'd1);
      bus_write(REG_SHADE, 32'd1);
      bus_write(REG_START, 32'd0);
      send_shaded(val[1], dir[1], mag[1]);
      wait_idle();
      read_pixel(0, 1'b0, acc, mw);
      expect64("reflectance map only", acc, {16'd1600, 16'd3187, 16'd2362, 16'd1675});
      bus_write(REG_SHADE, 32'd2);
      bus_write(REG_START, 32'd0);
      send_shaded(val[1], dir[1], mag[1]);
      wait_idle();
      read_pixel(0, 1'b0, acc, mw);
      expect64("gradient opacity only", acc, {16'd1200, 16'd1875, 16'd937, 16'd468});
      // Rounded: a' = (100 * 97 + 64) >> 7 = 76 (75 truncated), w = 1216.
      bus_write(REG_CTRL, 32'd1);
      bus_write(REG_START, 32'd0);
      send_shaded(val[1], dir[1], 8'd6);
      wait_idle();
      read_pixel(0, 1'b0, acc, mw);
      expect64("gradient opacity only, nearest, Fg 97", acc,
               {16'd1216, 16'd1900, 16'd950, 16'd475});
      bus_write(REG_CTRL, 32'd0);
      bus_write(REG_SHADE, 32'd3);
    end
    // Plain voxels with shading on: the worked example (B = 12, trunc, the
    // entry 64, 255, 128, 0 twice), one voxel a word through VOXEL1.
    if (AccWidth == 12) begin
      bus_write(REG_CTRL, 32'd0);
      bus_write(REG_RAY_LEN, 32'd2);
      bus_write(REG_START, 32'd0);
      bus_write(FIFO, {16'd10, 16'd10});
      wait_idle();
      read_pixel(0, 1'b0, acc, mw);
      expect64("plain voxels, shading on (the worked example)", acc,
               {16'd1536, 16'd3060, 16'd1536, 16'd0});
    end
    $display("imp shading agrees: %0d checks (B = %0d; trunc and nearest)", checks, AccWidth);
    $finish;
  end
endmodule : vrc_imp_shade_tb
