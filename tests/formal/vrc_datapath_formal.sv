// Formal harness of vrc_datapath (the contract of shared/spec/DATAPATH.md):
// the table entry, clear, enable, rounding and reset are unconstrained
// inputs, except that an enabled entry's opacity is at most 128 (the loader
// refuses any other table). Read by scripts/formal.sh with
// `read_verilog -sv -formal`; the properties are immediate assertions inside
// always blocks, which Yosys 0.23 turns into $assert cells for yosys-smtbmc.
//
//   P1  A <= ONE                                  (opacity never exceeds 1.0)
//   P2  t = ONE - A stays in 0 .. ONE, and w <= t (the subtractor, multiplier 1)
//   P3  no accumulator wraps: each of the four never decreases except on a
//       clear, and a colour channel that would pass 2^B - 1 holds 2^B - 1
//   P4  clear (and reset) puts all four at zero
//   P5  each sample is exactly the contract's update (a one-step model)
//   P6  since a clear, while every sample truncated: 128 * C <= 255 * A, so
//       a colour channel never saturates in `trunc` (saturation needs
//       rounding); this is also the invariant that makes P3 inductive
//   P7  opaque_o == (A == ONE), sat_o only on an enabled, clamped sample
//
// Covers (reachability, `make formal` runs them): A reaches ONE, a colour
// channel saturates, each rounding mode samples.
module vrc_datapath_formal #(
  parameter int AccWidth = 12
) (
  input logic        clk_i,
  input logic        rst_ni,
  input logic        clear_i,
  input logic        en_i,
  input logic [31:0] entry_i,
  input logic        round_i
);
  localparam int B = AccWidth;
  localparam logic [B-1:0] ONE = {1'b1, {(B - 1){1'b0}}};
  localparam logic [B-1:0] MAX = {B{1'b1}};

  logic [B-1:0] acc_a, acc_r, acc_g, acc_b;
  logic         sat, opaque;

  vrc_datapath #(
    .AccWidth(AccWidth)
  ) u_dut (
    .clk_i   (clk_i),
    .rst_ni  (rst_ni),
    .clear_i (clear_i),
    .en_i    (en_i),
    .entry_i (entry_i),
    .round_i (round_i),
    .acc_a_o (acc_a),
    .acc_r_o (acc_r),
    .acc_g_o (acc_g),
    .acc_b_o (acc_b),
    .sat_o   (sat),
    .opaque_o(opaque)
  );

`ifdef FORMAL
  // The contract's arithmetic, in widths that cannot overflow.
  logic [7:0]     alpha, red, green, blue;
  logic [B-1:0]   t;
  logic [B+8:0]   h, w;
  logic [B+8:0]   inc_r, inc_g, inc_b;
  logic [B+8:0]   sum_r, sum_g, sum_b;
  logic [B+8:0]   exp_a, exp_r, exp_g, exp_b;

  assign alpha = entry_i[31:24];
  assign red   = entry_i[23:16];
  assign green = entry_i[15:8];
  assign blue  = entry_i[7:0];
  assign t     = ONE - acc_a;
  assign h     = round_i ? (B + 9)'(64) : '0;
  assign w     = ((B + 9)'(t) * (B + 9)'(alpha) + h) >> 7;
  assign inc_r = (w * (B + 9)'(red) + h) >> 7;
  assign inc_g = (w * (B + 9)'(green) + h) >> 7;
  assign inc_b = (w * (B + 9)'(blue) + h) >> 7;
  assign sum_r = (B + 9)'(acc_r) + inc_r;
  assign sum_g = (B + 9)'(acc_g) + inc_g;
  assign sum_b = (B + 9)'(acc_b) + inc_b;
  assign exp_a = (B + 9)'(acc_a) + w;
  assign exp_r = (sum_r > (B + 9)'(MAX)) ? (B + 9)'(MAX) : sum_r;
  assign exp_g = (sum_g > (B + 9)'(MAX)) ? (B + 9)'(MAX) : sum_g;
  assign exp_b = (sum_b > (B + 9)'(MAX)) ? (B + 9)'(MAX) : sum_b;

  // The contract's input domain: only a table entry with a <= 128 is ever
  // looked up.
  always_comb begin
    if (en_i) assume (alpha <= 8'd128);
  end

  // Whether every sample since the last clear (or reset) truncated.
  logic all_trunc_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      all_trunc_q <= 1'b1;
    end else if (clear_i) begin
      all_trunc_q <= 1'b1;
    end else if (en_i && round_i) begin
      all_trunc_q <= 1'b0;
    end
  end

  logic would_sat;
  assign would_sat = (sum_r > (B + 9)'(MAX)) || (sum_g > (B + 9)'(MAX)) ||
                     (sum_b > (B + 9)'(MAX));

  // One-step history for the update properties.
  logic         past_valid_q, past_run_q, past_clear_q, past_en_q;
  logic [B-1:0] past_a_q, past_r_q, past_g_q, past_b_q;
  logic [B+8:0] past_exp_a_q, past_exp_r_q, past_exp_g_q, past_exp_b_q;
  initial past_valid_q = 1'b0;
  always_ff @(posedge clk_i) begin
    past_valid_q <= 1'b1;
    past_run_q   <= rst_ni;
    past_clear_q <= clear_i;
    past_en_q    <= en_i;
    past_a_q     <= acc_a;
    past_r_q     <= acc_r;
    past_g_q     <= acc_g;
    past_b_q     <= acc_b;
    past_exp_a_q <= exp_a;
    past_exp_r_q <= exp_r;
    past_exp_g_q <= exp_g;
    past_exp_b_q <= exp_b;
  end

  // A run starts in reset: the accumulators have no other initial value.
  always_comb begin
    if ($initstate) assume (!rst_ni);
  end

  // The invariants: hold in every state.
  always_comb begin
    // P1, P2.
    assert (acc_a <= ONE);
    assert (t <= ONE);
    if (en_i) assert (w <= (B + 9)'(t));
    // P6: truncation alone never carries a channel past its exact bound.
    if (all_trunc_q) begin
      assert ((B + 16)'(acc_r) * 128 <= (B + 16)'(acc_a) * 255);
      assert ((B + 16)'(acc_g) * 128 <= (B + 16)'(acc_a) * 255);
      assert ((B + 16)'(acc_b) * 128 <= (B + 16)'(acc_a) * 255);
    end
    // P7.
    assert (opaque == (acc_a == ONE));
    if (en_i) assert (sat == would_sat);
    else      assert (!sat);
    // P4 (reset): an asynchronous reset clears at once.
    if (!rst_ni) begin
      assert (acc_a == '0 && acc_r == '0 && acc_g == '0 && acc_b == '0);
    end
  end

  // The update properties: what the last rising edge stored.
  always_comb begin
    if (past_valid_q && past_run_q && rst_ni) begin
      if (past_clear_q) begin
        // P4.
        assert (acc_a == '0);
        assert (acc_r == '0);
        assert (acc_g == '0);
        assert (acc_b == '0);
      end else begin
        // P3: never decreases.
        assert (acc_a >= past_a_q);
        assert (acc_r >= past_r_q);
        assert (acc_g >= past_g_q);
        assert (acc_b >= past_b_q);
        if (past_en_q) begin
          // P5: exactly the contract, whose clamp at 2^B - 1 is what keeps
          // a channel from wrapping.
          assert ((B + 9)'(acc_a) == past_exp_a_q);
          assert ((B + 9)'(acc_r) == past_exp_r_q);
          assert ((B + 9)'(acc_g) == past_exp_g_q);
          assert ((B + 9)'(acc_b) == past_exp_b_q);
        end else begin
          assert (acc_a == past_a_q && acc_r == past_r_q &&
                  acc_g == past_g_q && acc_b == past_b_q);
        end
      end
    end
  end

  // Reachability: the corners the tests must also reach.
  always_comb begin
    if (rst_ni) begin
      cover (opaque);                             // early opacity 1.0
      cover (sat && round_i);                     // saturation, nearest
      cover (sat && !round_i);                    // saturation, trunc (after nearest)
      cover (en_i && alpha == 8'd1 && w != '0);   // the faintest sample counts
    end
  end
`endif
endmodule : vrc_datapath_formal
