// SPDX-License-Identifier: MIT
// The ray-casting front end (rtl/raycast/vrc_rc_front.f) under Icarus,
// against the contract written here a second time, in SystemVerilog
// (docs/DATAPATH.md): the trilinear value as the eight products' sum
// (random corners and weights, and every weight triple of a coarse grid
// with corners at 0 / 65535), the gradient block's interpolated gradient
// (a floor) with its direction and magnitude indices (the anchor table and
// random gradients, r = 8 .. 16), and the ray generator's beats for three
// views of the contract's basis table (every position, n_in flag, cell,
// fraction; the worked example's 40 n_in samples), then five more views
// with leap_i at random beats, each next k checked against the first
// sample outside the beat's 8^3 block found by stepping (at most 16 on).
// Prints "rc front
// agrees" or MISMATCH lines. Seed: +seed=N (default 1).
`timescale 1ns/1ns
module vrc_rc_front_tb;
  logic clk = 1'b0, rst_n = 1'b0;
  always #1 clk = !clk;
  int errors = 0, seed = 1;
  // A broken block stops the run early (make mutate waits for it).
  always @(posedge clk) if (errors > 20) begin
    $display("MISMATCH: more than 20 errors, stopping");
    $finish;
  end

  // ---- the contract's value, its gradient and its indices --------------
  longint cv [8];     // the corners of the sample in hand
  longint cg [24];    // corner k's gradient component q at 3k + q
  function automatic longint flat(input int fx, fy, fz);
    longint s = 0;
    for (int k = 0; k < 8; k++) begin
      s += longint'((k & 1) ? fx : 256 - fx) * longint'((k & 2) ? fy : 256 - fy) *
           longint'((k & 4) ? fz : 256 - fz) * cv[k];
    end
    return (s + 64'sd8388608) >>> 24;
  endfunction
  function automatic int dir_index(input longint gx, gy, gz);
    longint ax = gx < 0 ? -gx : gx, ay = gy < 0 ? -gy : gy, az = gz < 0 ? -gz : gz;
    longint l = ax + ay + az, x = gx, y = gy, i, j;
    if (l == 0) return 16384;
    if (gz < 0) begin
      x = gx < 0 ? ay - l : l - ay;
      y = gy < 0 ? ax - l : l - ax;
    end
    i = ((x + l) * 64) / l;
    j = ((y + l) * 64) / l;
    if (i > 127) i = 127;
    if (j > 127) j = 127;
    return int'(128 * j + i);
  endfunction
  function automatic int mag_index(input longint gx, gy, gz, input int bits);
    longint sq = gx * gx + gy * gy + gz * gz, lo = 0, hi = 64'd1 << 18, mid, r, m;
    while (lo < hi) begin  // the floor of the square root, by bisection
      mid = (lo + hi + 1) / 2;
      if (mid * mid <= sq) lo = mid;
      else hi = mid - 1;
    end
    r = lo;
    m = r >> (bits - 8);
    return m > 255 ? 255 : int'(m);
  endfunction

  // ---- the interpolator -------------------------------------------------
  logic [127:0] vox;
  logic [7:0]   fx, fy, fz;
  logic         iv, ivo, irdy;
  logic [15:0]  ival;
  logic [7:0]   itag, itag_o;
  vrc_rc_interp #(.VoxWidth(16), .Signed(0), .TagWidth(8)) u_interp (
    .clk_i(clk), .rst_ni(rst_n), .valid_i(iv), .ready_o(irdy), .vox_i(vox),
    .fx_i(fx), .fy_i(fy), .fz_i(fz), .tag_i(itag), .valid_o(ivo), .ready_i(1'b1),
    .value_o(ival), .tag_o(itag_o));
  longint iexp [256];
  int     ichecked = 0;
  always @(posedge clk) if (rst_n && ivo) begin
    if (ival !== 16'(iexp[itag_o])) begin
      errors++;
      if (errors < 10) $display("MISMATCH interp tag %0d: %0d, expected %0d", itag_o, ival, iexp[itag_o]);
    end
    ichecked++;
  end
  task automatic interp_one(input int a, b, c);
    for (int k = 0; k < 8; k++) vox[16*k +: 16] = cv[k][15:0];
    fx = a; fy = b; fz = c;
    iexp[itag] = flat(a, b, c);
    iv = 1'b1;
    @(posedge clk); #0.1;
    iv = 1'b0;
    itag = itag + 8'd1;
  endtask

  // ---- the gradient -----------------------------------------------------
  logic [24*17-1:0] gcorn;
  logic             gv, gvo, grdy;
  logic [4:0]       gbits;
  logic [50:0]      gout;
  logic [14:0]      gdir;
  logic [7:0]       gmag, gtag, gtag_o;
  vrc_rc_gradient #(.VoxWidth(16), .TagWidth(8)) u_grad (
    .clk_i(clk), .rst_ni(rst_n), .bits_i(gbits), .valid_i(gv), .ready_o(grdy),
    .grad_i(gcorn), .fx_i(fx), .fy_i(fy), .fz_i(fz), .tag_i(gtag), .valid_o(gvo),
    .ready_i(1'b1), .grad_o(gout), .dir_o(gdir), .mag_o(gmag), .tag_o(gtag_o));
  longint gexp [256][3];
  int     gdexp [256], gmexp [256], gchecked = 0;
  always @(posedge clk) if (rst_n && gvo) begin
    for (int c = 0; c < 3; c++) begin
      if (gout[17*c +: 17] !== 17'(gexp[gtag_o][c])) begin
        errors++;
        if (errors < 10) $display("MISMATCH gradient tag %0d comp %0d: %0d, expected %0d", gtag_o, c,
                                  $signed(gout[17*c +: 17]), gexp[gtag_o][c]);
      end
    end
    if (gdir !== 15'(gdexp[gtag_o]) || gmag !== 8'(gmexp[gtag_o])) begin
      errors++;
      if (errors < 10) $display("MISMATCH gradient tag %0d: dir %0d mag %0d, expected %0d %0d",
                                gtag_o, gdir, gmag, gdexp[gtag_o], gmexp[gtag_o]);
    end
    gchecked++;
  end
  task automatic grad_one(input int a, b, c);
    for (int k = 0; k < 24; k++) gcorn[k*17 +: 17] = cg[k][16:0];
    fx = a; fy = b; fz = c;
    for (int q = 0; q < 3; q++) begin
      for (int k = 0; k < 8; k++) cv[k] = cg[3*k+q];
      gexp[gtag][q] = flat(a, b, c);
    end
    gdexp[gtag] = dir_index(gexp[gtag][0], gexp[gtag][1], gexp[gtag][2]);
    gmexp[gtag] = mag_index(gexp[gtag][0], gexp[gtag][1], gexp[gtag][2], gbits);
    gv = 1'b1;
    @(posedge clk); #0.1;
    gv = 1'b0;
    gtag = gtag + 8'd1;
  endtask

  // ---- the ray generator ------------------------------------------------
  logic [53:0]  ru, rv, rd;
  logic [19:0]  ulo, vlo, klo, khi, rk;
  logic [14:0]  rw, rh, ri, rj;
  logic [47:0]  blo, bhi, dlast, rcell;
  logic         rstart, rbusy, rdone, rvalid, rin, rs, re, rfe, rleap = 1'b0;
  logic [119:0] rpos;
  logic [23:0]  rfrac;
  logic [2:0]   rlast;
  vrc_rc_raygen u_raygen (
    .clk_i(clk), .rst_ni(rst_n), .u_i(ru), .v_i(rv), .d_i(rd), .u_lo_i(ulo), .v_lo_i(vlo),
    .k_lo_i(klo), .k_hi_i(khi), .width_i(rw), .height_i(rh), .box_lo_i(blo), .box_hi_i(bhi),
    .dim_last_i(dlast), .start_i(rstart), .busy_o(rbusy), .done_o(rdone), .skip_i(1'b0),
    .skip_k_i(20'd0), .leap_i(rleap), .valid_o(rvalid), .ready_i(1'b1), .pix_i_o(ri), .pix_j_o(rj), .k_o(rk),
    .pos_o(rpos), .inside_o(rin), .cell_o(rcell), .frac_o(rfrac), .last_o(rlast),
    .ray_start_o(rs), .ray_end_o(re), .frame_end_o(rfe));

  function automatic longint fdiv(input longint a, b);  // floor, b > 0
    return a >= 0 ? a / b : -((-a + b - 1) / b);
  endfunction
  // One view of a whole n0 x n1 x n2 volume; returns its inside samples.
  int u [3], v [3], d [3], n [3], bq [9];
  // docs/DATAPATH.md's anchor table: G, index, magnitude index r = 8, r = 16.
  int rows [54];
  task automatic row(input int r, gx, gy, gz, dir, m8, m16);
    rows[6 * r] = gx; rows[6 * r + 1] = gy; rows[6 * r + 2] = gz;
    rows[6 * r + 3] = dir; rows[6 * r + 4] = m8; rows[6 * r + 5] = m16;
  endtask
  task automatic set_view(input int ux, uy, uz, vx, vy, vz, dx, dy, dz, nx, ny, nz);
    u[0] = ux; u[1] = uy; u[2] = uz; v[0] = vx; v[1] = vy; v[2] = vz;
    d[0] = dx; d[1] = dy; d[2] = dz; n[0] = nx; n[1] = ny; n[2] = nz;
  endtask
  longint lo [3], hi [3], p [3];
  // Leaps (leap_on): a beat taken with leap_i goes on to the first sample
  // past its 8^3 block (P >>> 19 per axis), at most 16 samples on.
  int leap_on = 0, leaps = 0, leap_far = 0;
  function automatic int leap_ref(input longint q0, q1, q2);
    int t;
    t = 1;
    while (t < 16 && ((q0 + t * longint'(d[0])) >>> 19) == (q0 >>> 19) &&
           ((q1 + t * longint'(d[1])) >>> 19) == (q1 >>> 19) &&
           ((q2 + t * longint'(d[2])) >>> 19) == (q2 >>> 19)) begin
      t++;
    end
    return t;
  endfunction
  // At the falling edge, the beat shown: k as its ray's last beat and the
  // leap asked with it say; then whether this beat leaps (taken at the
  // rising edge).
  longint want_k;
  bit pend = 1'b0;
  always @(negedge clk) begin
    if (rvalid) begin
      if (pend && rk !== 20'(want_k)) begin
        errors++;
        if (errors < 10) $display("MISMATCH raygen leap pixel %0d,%0d: k %0d, expected %0d",
                                  ri, rj, $signed(rk), want_k);
      end
      rleap = leap_on != 0 && ($urandom & 1) != 0;
      pend = !re;
      want_k = longint'($signed(rk)) + 1;
      if (rleap && !re) begin
        want_k = longint'($signed(rk)) + leap_ref($signed(rpos[0 +: 40]), $signed(rpos[40 +: 40]),
                                                 $signed(rpos[80 +: 40]));
        leaps++;
        if (want_k > longint'($signed(rk)) + 1) leap_far++;
      end
    end else begin
      rleap = 1'b0;
    end
  end
  task automatic view(output int n_in);
    longint mn, mx, s;
    for (int a = 0; a < 3; a++) begin
      bq[a] = u[a]; bq[3 + a] = v[a]; bq[6 + a] = d[a];
    end
    for (int q = 0; q < 3; q++) begin
      mn = 64'sh7fffffffffffffff; mx = -mn;
      for (int c = 0; c < 8; c++) begin
        s = 0;
        for (int a = 0; a < 3; a++) s += longint'(((c >> a) & 1) ? n[a] - 1 : 0) * bq[3 * q + a];
        if (s < mn) mn = s;
        if (s > mx) mx = s;
      end
      lo[q] = -fdiv(-mn, 65536);
      hi[q] = fdiv(mx, 65536);
    end
    for (int a = 0; a < 3; a++) begin
      ru[18*a +: 18] = u[a]; rv[18*a +: 18] = v[a]; rd[18*a +: 18] = d[a];
      blo[16*a +: 16] = 0; bhi[16*a +: 16] = n[a] - 1; dlast[16*a +: 16] = n[a] - 1;
    end
    ulo = lo[0]; vlo = lo[1]; klo = lo[2]; khi = hi[2];
    rw = hi[0] - lo[0] + 1; rh = hi[1] - lo[1] + 1;
    n_in = 0;
    rstart = 1'b1;
    @(posedge clk); #0.1;
    rstart = 1'b0;
    while (!rdone) begin
      if (rvalid) begin
        bit in = $signed(rk) <= hi[2];
        for (int a = 0; a < 3; a++) begin
          p[a] = (lo[0] + longint'(ri)) * u[a] + (lo[1] + longint'(rj)) * v[a] + longint'($signed(rk)) * d[a];
          if (rpos[40*a +: 40] !== 40'(p[a])) begin
            errors++;
            if (errors < 10) $display("MISMATCH raygen pixel %0d,%0d k %0d axis %0d: %0d, expected %0d",
                                      ri, rj, $signed(rk), a, $signed(rpos[40*a +: 40]), p[a]);
          end
          in = in && p[a] >= 0 && p[a] <= longint'(n[a] - 1) * 65536;
        end
        if (rin !== 1'(in)) begin
          errors++;
          if (errors < 10) $display("MISMATCH raygen pixel %0d,%0d k %0d: n_in %0d", ri, rj, $signed(rk), rin);
        end
        if (in) begin
          n_in++;
          for (int a = 0; a < 3; a++) begin
            if (rcell[16*a +: 16] !== p[a][31:16] || rfrac[8*a +: 8] !== p[a][15:8]) begin
              errors++;
              if (errors < 10) $display("MISMATCH raygen cell/fraction axis %0d", a);
            end
          end
        end
        if (re !== 1'($signed(rk) >= hi[2]) || rs !== 1'($signed(rk) == lo[2])) begin
          errors++;
          if (errors < 10) $display("MISMATCH raygen ray markers at k %0d", $signed(rk));
        end
      end
      @(posedge clk); #0.1;
    end
  endtask

  initial begin
    int n_in, top;
    if ($value$plusargs("seed=%d", seed)) $display("vrc_rc_front_tb: +seed given");
    $display("vrc_rc_front_tb: seed %0d", seed);
    top = $urandom(seed);
    iv = 0; gv = 0; rstart = 0; itag = 0; gtag = 0; gbits = 16;
    repeat (2) @(posedge clk);
    #0.1 rst_n = 1'b1;
    // The interpolator: random corners and weights, then a grid of weight
    // triples with corners at the extremes.
    for (int t = 0; t < 8000; t++) begin
      for (int k = 0; k < 8; k++) cv[k] = $urandom & 16'hffff;
      interp_one($urandom & 255, $urandom & 255, $urandom & 255);
    end
    for (int a = 0; a < 256; a += 15)
      for (int b = 0; b < 256; b += 17)
        for (int c = 0; c < 256; c += 5) begin
          for (int k = 0; k < 8; k++) cv[k] = (((a ^ b ^ c) >> (k % 4)) & 1) ? 65535 : 0;
          cv[(a + b + c) % 8] = 65535;
          interp_one(a, b, c);
          interp_one(255 - a, 255 - b, 255 - c);
        end
    // The gradient: the anchor table, then random corners at every r.
    row(0, 0, 0, 5, 8256, 5, 0);          row(1, 3, -4, 0, 3547, 5, 0);
    row(2, 1, 2, -3, 15082, 3, 0);        row(3, 0, 0, 0, 16384, 0, 0);
    row(4, -7, 0, -1, 9216, 7, 0);        row(5, 0, 0, -9, 16383, 9, 0);
    row(6, 5, 0, 0, 8319, 5, 0);          row(7, 100, -200, -300, 1386, 255, 1);
    row(8, 3000, 4000, 0, 12891, 255, 19);
    begin
      for (int r = 0; r < 9; r++) begin
        if (dir_index(rows[6 * r + 0], rows[6 * r + 1], rows[6 * r + 2]) != rows[6 * r + 3] ||
            mag_index(rows[6 * r + 0], rows[6 * r + 1], rows[6 * r + 2], 8) != rows[6 * r + 4] ||
            mag_index(rows[6 * r + 0], rows[6 * r + 1], rows[6 * r + 2], 16) != rows[6 * r + 5]) begin
          errors++;
          $display("MISMATCH the testbench's own reference at anchor row %0d", r);
        end
        for (int k = 0; k < 24; k++) cg[k] = rows[6 * r + k % 3];
        grad_one(91, 3, 250);
      end
    end
    for (int bits = 8; bits <= 16; bits++) begin
      repeat (30) @(posedge clk);
      #0.1 gbits = bits;
      top = (1 << bits) - 1;
      for (int t = 0; t < 600; t++) begin
        for (int k = 0; k < 24; k++) begin
          cg[k] = longint'($urandom % (2 * top + 1)) - top;
          if (t % 7 == 0) cg[k] = (($urandom & 1) ? top : -top);
        end
        grad_one($urandom & 255, $urandom & 255, $urandom & 255);
      end
    end
    repeat (30) @(posedge clk);
    // The ray generator: three rows of the contract's basis table.
    set_view(56756, 0, -32768, 0, 65536, 0, 32768, 0, 56756, 4, 4, 4);
    view(n_in);
    if (n_in != 40) begin
      errors++;
      $display("MISMATCH worked example: %0d n_in samples, expected 40", n_in);
    end
    set_view(46341, 0, -46341, 23170, 56756, 23170, 40132, -32768, 40132, 5, 6, 7);
    view(n_in);
    set_view(56756, 0, 32768, 23170, 46341, -40132, -23170, 46341, 40132, 3, 8, 5);
    view(n_in);
    // Leaps at random beats: unit views of volumes over many blocks, D
    // along an axis and a diagonal (rays on the blocks' faces and through
    // their corners), short D (more than 16 samples a block) and negative.
    leap_on = 1;
    set_view(56756, 0, -32768, 0, 65536, 0, 32768, 0, 56756, 21, 19, 23);
    view(n_in);
    set_view(65536, 0, 0, 0, 65536, 0, 0, 0, 65536, 20, 18, 19);
    view(n_in);
    set_view(46341, 0, -46341, 23170, 56756, 23170, -37837, 37837, 37837, 19, 22, 18);
    view(n_in);
    set_view(56756, 0, 32768, 23170, 46341, -40132, -2317, 4634, -4013, 9, 17, 10);
    view(n_in);
    set_view(65536, 0, 0, 0, 0, 65536, 0, -3000, 0, 6, 40, 5);
    view(n_in);
    leap_on = 0;
    if (leaps < 1000 || leap_far < 500) begin
      errors++;
      $display("MISMATCH: %0d leaps, %0d of them far", leaps, leap_far);
    end
    repeat (5) @(posedge clk);
    $display("interp %0d samples, gradient %0d samples, %0d leaps (%0d past a sample) checked",
             ichecked, gchecked, leaps, leap_far);
    if (errors == 0 && ichecked > 8000 && gchecked == 9 + 9 * 600) $display("rc front agrees");
    else $display("MISMATCH: %0d errors", errors);
    $finish;
  end
endmodule : vrc_rc_front_tb
