// Formal harness of vrc_il_mul (rtl/il/vrc_il_mul.sv), the interleaved
// core's pipelined B x 8 multiplier: three clocks after x_i, y_i and
// round_i, prod_o is exactly x_i * y_i + 64 * round_i, for any operands
// (the operands and reset are unconstrained inputs). Read by
// scripts/formal.sh with `read_verilog -sv -formal`; BMC from reset and
// induction (k = 3: the pipeline's own registers need no invariant of their
// own once three clocks have passed through them).
//
// This is what lets the datapath's proof (vrc_datapath_il_props.svh) use
// tests/formal/vrc_il_mul_spec.sv in place of the multiplier: the two are
// equal, clock for clock, by this proof.
//
//   M1  prod_o == x * y + 64 * round of three clocks before
module vrc_il_mul_formal #(
  parameter int AccWidth = 12
) (
  input logic                clk_i,
  input logic                rst_ni,
  input logic [AccWidth-1:0] x_i,
  input logic [7:0]          y_i,
  input logic                round_i
);
  localparam int W = AccWidth;

  logic [W+7:0] prod;

  vrc_il_mul #(
    .AccWidth(AccWidth)
  ) u_dut (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .x_i    (x_i),
    .y_i    (y_i),
    .round_i(round_i),
    .prod_o (prod)
  );

`ifdef FORMAL
  // The product of the contract, delayed as the pipeline delays it; reset
  // as the pipeline is (0 * 0 + 0).
  logic [W+7:0] want_d, want1_q, want2_q, want3_q;
  assign want_d = {8'b0, x_i} * {{W{1'b0}}, y_i} + {{(W + 1){1'b0}}, round_i, 6'b0};
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      want1_q <= '0;
      want2_q <= '0;
      want3_q <= '0;
    end else begin
      want1_q <= want_d;
      want2_q <= want1_q;
      want3_q <= want2_q;
    end
  end

  always_comb begin
    if ($initstate) assume (!rst_ni);
    assert (prod == want3_q);  // M1
  end
`endif
endmodule : vrc_il_mul_formal
