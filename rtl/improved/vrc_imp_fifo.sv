// SPDX-License-Identifier: MIT
// The improved board's voxel FIFO: a synchronous first-in first-out queue of
// bus words between the PCI burst writes and the lookup sequencer, so that the
// bus and the datapath each run at their own rate. Depth is a power of two.
module vrc_imp_fifo #(
  parameter int Width = 33,
  parameter int Depth = 64
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             push_i,
  input  logic [Width-1:0] wdata_i,
  output logic             full_o,
  input  logic             pop_i,
  output logic [Width-1:0] rdata_o,
  output logic             empty_o
);
  localparam int PtrWidth = $clog2(Depth);

  logic [Width-1:0]  mem_q [Depth];
  logic [PtrWidth:0] wptr_q, rptr_q;
  logic              do_push, do_pop;

  assign empty_o = (wptr_q == rptr_q);
  assign full_o  = (wptr_q[PtrWidth-1:0] == rptr_q[PtrWidth-1:0]) &&
                   (wptr_q[PtrWidth] != rptr_q[PtrWidth]);
  assign do_push = push_i && !full_o;
  assign do_pop  = pop_i && !empty_o;
  assign rdata_o = mem_q[rptr_q[PtrWidth-1:0]];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      wptr_q <= '0;
      rptr_q <= '0;
    end else begin
      if (do_push) wptr_q <= wptr_q + 1'b1;
      if (do_pop)  rptr_q <= rptr_q + 1'b1;
`ifdef VRC_ASSERT
      assert (!(push_i && full_o)) else $error("vrc_imp_fifo: push while full");
      assert (!(pop_i && empty_o)) else $error("vrc_imp_fifo: pop while empty");
`endif
    end
  end

  // The storage has no reset: it is only read where it was written.
  always_ff @(posedge clk_i) begin
    if (do_push) mem_q[wptr_q[PtrWidth-1:0]] <= wdata_i;
  end
endmodule : vrc_imp_fifo
