// SPDX-License-Identifier: MIT
// The ray-casting core's fault block (docs/RAYCAST.md "Faults, probes and
// traces"): one bit of one of the core's registers flipped or stuck, for
// testing the checkers (vrc compare --inject-fault). The registers' values
// pass through here on their way from the register, so a fault acts on
// everything downstream of it; the register itself (and a bus read of it)
// keeps the value written. With reg_i = FaultNone it is wires.
//
//   reg_i     register                               bits
//   1 .. 4    A, Cr, Cg, Cb (the datapath's, masks     AccWidth
//             out: acc_*_o, applied in the register)
//   5         STOP_AT                                  17
//   6         the basis {D, V, U}, 18 bits an axis     162
//   7         the ranges {K_HI, K_LO, V_LO, U_LO}      80
//   8         the occupancy map's skip bit as read     1
//   9         the cache line's 8 corners out           128 (corner n at 16n)
//   10        the table entry into the datapath        32
//
// kind_i: 0 flip (XOR), 1 stuck at 0, 2 stuck at 1. A held register's
// flipped bit stays flipped while the fault is on; the board turns a flip
// of an accumulator on for one edge only (sim/board_rc_impl.h).
module vrc_rc_fault #(
  parameter int AccWidth = 12
) (
  input  logic [3:0]            reg_i,
  input  logic [1:0]            kind_i,
  input  logic [7:0]            bit_i,
  // The registers' values in, and as the core sees them out.
  input  logic [16:0]           stop_at_i,
  input  logic [161:0]          basis_i,
  input  logic [79:0]           range_i,
  input  logic                  occ_skip_i,
  input  logic [127:0]          vox_i,
  input  logic [31:0]           entry_i,
  output logic [16:0]           stop_at_o,
  output logic [161:0]          basis_o,
  output logic [79:0]           range_o,
  output logic                  occ_skip_o,
  output logic [127:0]          vox_o,
  output logic [31:0]           entry_o,
  // The accumulators' masks ({A, Cr, Cg, Cb}, A on top: vrc_datapath's).
  output logic [4*AccWidth-1:0] acc_xor_o,
  output logic [4*AccWidth-1:0] acc_set_o,
  output logic [4*AccWidth-1:0] acc_clr_o
);
  localparam logic [3:0] FaultA = 4'd1, FaultStop = 4'd5, FaultBasis = 4'd6,
                         FaultRange = 4'd7, FaultOcc = 4'd8, FaultLine = 4'd9,
                         FaultEntry = 4'd10;

  // One bit set at bit_i of a 162-bit word, shared by every register.
  logic [161:0] one;
  assign one = 162'(1) << bit_i;


  logic [161:0] m_stop, m_basis, m_range, m_occ, m_vox, m_entry;
  assign m_stop  = reg_i == FaultStop ? one : '0;
  assign m_basis = reg_i == FaultBasis ? one : '0;
  assign m_range = reg_i == FaultRange ? one : '0;
  assign m_occ   = reg_i == FaultOcc ? one : '0;
  assign m_vox   = reg_i == FaultLine ? one : '0;
  assign m_entry = reg_i == FaultEntry ? one : '0;

  // A value with the fault's mask m: flipped, cleared or set.
  logic flip, clr, set;
  assign flip = kind_i == 2'd0;
  assign clr  = kind_i == 2'd1;
  assign set  = kind_i == 2'd2;
  logic [161:0] d_stop, d_range, d_occ, d_vox, d_entry;
  logic [161:0] r_stop, r_range, r_occ, r_vox, r_entry, r_basis;
  assign d_stop  = 162'(stop_at_i);
  assign d_range = 162'(range_i);
  assign d_occ   = 162'(occ_skip_i);
  assign d_vox   = 162'(vox_i);
  assign d_entry = 162'(entry_i);
  assign r_stop  = flip ? d_stop ^ m_stop : clr ? d_stop & ~m_stop : set ? d_stop | m_stop : d_stop;
  assign r_range = flip ? d_range ^ m_range : clr ? d_range & ~m_range
                 : set ? d_range | m_range : d_range;
  assign r_occ   = flip ? d_occ ^ m_occ : clr ? d_occ & ~m_occ : set ? d_occ | m_occ : d_occ;
  assign r_vox   = flip ? d_vox ^ m_vox : clr ? d_vox & ~m_vox : set ? d_vox | m_vox : d_vox;
  assign r_entry = flip ? d_entry ^ m_entry : clr ? d_entry & ~m_entry
                 : set ? d_entry | m_entry : d_entry;
  assign r_basis = flip ? basis_i ^ m_basis : clr ? basis_i & ~m_basis
                 : set ? basis_i | m_basis : basis_i;
  assign stop_at_o  = r_stop[16:0];
  assign basis_o    = r_basis;
  assign range_o    = r_range[79:0];
  assign occ_skip_o = r_occ[0];
  assign vox_o      = r_vox[127:0];
  assign entry_o    = r_entry[31:0];

  // The accumulators: register 1 + c is A, Cr, Cg, Cb for c = 0 .. 3.
  logic [4*AccWidth-1:0] m_acc;
  always_comb begin
    m_acc = '0;
    for (int c = 0; c < 4; c++) begin
      if (reg_i == FaultA + 4'(c) && {24'd0, bit_i} < AccWidth) begin
        m_acc[(3 - c) * AccWidth + 32'(bit_i)] = 1'b1;
      end
    end
  end
  assign acc_xor_o = kind_i == 2'd0 ? m_acc : '0;
  assign acc_clr_o = kind_i == 2'd1 ? m_acc : '0;
  assign acc_set_o = kind_i == 2'd2 ? m_acc : '0;

  logic unused_high;
  assign unused_high = ^{r_stop[161:17], r_range[161:80], r_occ[161:1], r_vox[161:128],
                         r_entry[161:32]};
endmodule : vrc_rc_fault
