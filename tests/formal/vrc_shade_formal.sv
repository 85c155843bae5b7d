// SPDX-License-Identifier: MIT
// The improved core's shading stage (rtl/improved/vrc_shade_color.sv,
// vrc_shade_opacity.sv) against the contract's shaded sample written another
// way (tests/formal/vrc_shade_ref.sv): two combinational miters, every input
// free, proved by scripts/formal.sh (group SHADE) with ABC on the AIGER file
// Yosys writes (iprove) and, in the full run, with yosys-smtbmc on z3 over
// one step, which for a circuit without state is a proof for all inputs.
//
//   S1  vrc_shade_color: for every X, Fd, Fs in 0..255 and either rounding,
//       X' == min((X Fd + 255 Fs + h) >> 7, 255) as the reference has it;
//       and Fd = 128, Fs = 0 gives X' = X (the stage is the identity
//       without --shade).
//   S2  vrc_shade_opacity: for every a, Fg in 0..128 (the table's opacity,
//       and vrc_imp_gtable's clamp) and either rounding, a' == (a Fg + h) >> 7
//       as the reference has it, a' <= a, and Fg = 128 gives a' = a.
//
// The stage has no width parameter: vrc_imp_top (through vrc_imp_stream)
// instantiates these modules as they are at every AccWidth (scripts/formal.sh,
// WIDTHS, checks that at B = 8..16), so the proof holds at every width the
// improved core is built for.
module vrc_shade_color_formal (
  input logic [7:0] color_i,
  input logic [7:0] fd_i,
  input logic [7:0] fs_i,
  input logic       round_i
);
  logic [7:0] dut, ref_x;
  vrc_shade_color u_dut (
    .color_i(color_i),
    .fd_i   (fd_i),
    .fs_i   (fs_i),
    .round_i(round_i),
    .color_o(dut)
  );
  vrc_ref_shade_channel u_ref (
    .round_i(round_i),
    .color_i(color_i),
    .fd_i   (fd_i),
    .fs_i   (fs_i),
    .color_o(ref_x)
  );
`ifdef FORMAL
  // Implications, not `if`: the assertions are whole expressions (no
  // undefined value when a condition is false, so the AIGER has no x).
  always_comb begin
    assert (dut == ref_x);
    assert (!(fd_i == 8'd128 && fs_i == 8'd0) || dut == color_i);
  end
`endif
endmodule : vrc_shade_color_formal

module vrc_shade_opacity_formal (
  input logic [7:0] alpha_i,
  input logic [7:0] fg_i,
  input logic       round_i
);
  logic [7:0] dut, ref_a;
  vrc_shade_opacity u_dut (
    .alpha_i(alpha_i),
    .fg_i   (fg_i),
    .round_i(round_i),
    .alpha_o(dut)
  );
  vrc_ref_shade_alpha u_ref (
    .round_i(round_i),
    .alpha_i(alpha_i),
    .fg_i   (fg_i),
    .alpha_o(ref_a)
  );
`ifdef FORMAL
  // The contract's domain as implications, not assumptions: outside it
  // nothing is claimed, and nothing can make the proof vacuous.
  logic in_domain;
  assign in_domain = alpha_i <= 8'd128 && fg_i <= 8'd128;
  always_comb begin
    assert (!in_domain || dut == ref_a);
    assert (!in_domain || dut <= alpha_i);
    assert (!in_domain || fg_i != 8'd128 || dut == alpha_i);
  end
`endif
endmodule : vrc_shade_opacity_formal
