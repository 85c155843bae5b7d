// SPDX-License-Identifier: MIT
// The shaded sample of docs/DATAPATH.md ("The shaded sample") written from
// the page in another form than rtl/improved/, for the proof of
// tests/formal/vrc_shade_formal.sv (scripts/formal.sh, group SHADE):
//
//   a' = (a * Fg + h) >> 7
//   X' = min((X * Fd + 255 * Fs + h) >> 7, 255)
//
//   - every product is the sum of the shifted partial products that the
//     second operand's set bits select (vrc_ref_mul8 of
//     tests/formal/vrc_contract_ref.sv, in 32 bits), where the RTL writes
//     `*`; 255 * Fs is that sum over all eight bits of 255, Fs + 2 Fs + ...
//     + 128 Fs, where the RTL writes (Fs << 8) - Fs;
//   - the shift with its rounding half is floor(p / 128) plus a rounding bit
//     from the remainder, p mod 128 >= 64 under nearest, in 32 bits (the RTL
//     adds 64 and keeps bits 14..7);
//   - the clamp compares the 32-bit quotient with 255 (the RTL tests the
//     carry bits 16..15 of a 17-bit sum).
//
// Each module keeps its own hierarchy (keep_hierarchy), so that flattening
// and opt_merge cannot fold its cells into the RTL's: the solver equates two
// different circuits. Deliberately wrong contracts for
// `scripts/formal.sh --wrong-ref` (which must see the proof fail):
// VRC_SHADE_WRONG_ROUND drops the colour's rounding bit,
// VRC_SHADE_WRONG_CLAMP drops its clamp (the quotient wraps to 8 bits),
// VRC_SHADE_WRONG_ALPHA drops the opacity's rounding bit.

(* keep_hierarchy *)
module vrc_ref_shade_alpha (
  input  logic       round_i,
  input  logic [7:0] alpha_i,  // a, 0..128
  input  logic [7:0] fg_i,     // Fg, 0..128
  output logic [7:0] alpha_o   // a'
);
  logic [31:0] p, q, wide;
  logic [6:0]  rem;
  logic        round_bit;
  vrc_ref_mul8 #(                       // p = a * Fg, no rounding constant
    .XWidth(8)
  ) u_mul (
    .x_i(alpha_i),
    .y_i(fg_i),
    .p_o(p)
  );
  assign q   = p >> 7;                  // floor(a * Fg / 128)
  assign rem = 7'(p - (q << 7));        // its remainder, p - 128 q
`ifdef VRC_SHADE_WRONG_ALPHA
  assign round_bit = 1'b0;              // deliberately wrong: bit dropped
`else
  assign round_bit = round_i && rem >= 7'd64;
`endif
  assign wide    = q + 32'(round_bit);
  assign alpha_o = 8'(wide);            // <= a <= 128 in the domain

  logic unused_high;
  assign unused_high = ^wide[31:8];
endmodule : vrc_ref_shade_alpha

(* keep_hierarchy *)
module vrc_ref_shade_channel (
  input  logic       round_i,
  input  logic [7:0] color_i,  // X, 0..255
  input  logic [7:0] fd_i,     // Fd, 0..255
  input  logic [7:0] fs_i,     // Fs, 0..255
  output logic [7:0] color_o   // X'
);
  logic [31:0] diffuse, specular, p, q, wide;
  logic [6:0]  rem;
  logic        round_bit;
  vrc_ref_mul8 #(                       // X * Fd
    .XWidth(8)
  ) u_diffuse (
    .x_i(color_i),
    .y_i(fd_i),
    .p_o(diffuse)
  );
  vrc_ref_mul8 #(                       // 255 * Fs = Fs + 2 Fs + ... + 128 Fs
    .XWidth(8)
  ) u_specular (
    .x_i(fs_i),
    .y_i(8'd255),
    .p_o(specular)
  );
  assign p   = diffuse + specular;
  assign q   = p >> 7;                  // floor(p / 128)
  assign rem = 7'(p - (q << 7));        // its remainder
`ifdef VRC_SHADE_WRONG_ROUND
  assign round_bit = 1'b0;              // deliberately wrong: bit dropped
`else
  assign round_bit = round_i && rem >= 7'd64;
`endif
  assign wide = q + 32'(round_bit);
`ifdef VRC_SHADE_WRONG_CLAMP
  assign color_o = 8'(wide);            // deliberately wrong: no clamp
`else
  assign color_o = (wide > 32'd255) ? 8'd255 : 8'(wide);  // compare, not a carry
`endif

  logic unused_high;
  assign unused_high = ^wide[31:8];
endmodule : vrc_ref_shade_channel
