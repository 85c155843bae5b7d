// SPDX-License-Identifier: MIT
// Yosys techmap: a flip-flop becomes a wire (Q = D). scripts/formal.sh uses
// it for the interpolator's composition (tests/formal/vrc_rc_interp_formal.sv),
// whose every register is loaded each clock when ready_i is high.
(* techmap_celltype = "$dff" *)
module vrc_ff_to_wire #(
  parameter WIDTH = 1,
  parameter CLK_POLARITY = 1
) (
  input              CLK,
  input  [WIDTH-1:0] D,
  output [WIDTH-1:0] Q
);
  assign Q = D;
endmodule
