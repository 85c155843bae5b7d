// SPDX-License-Identifier: MIT
// The eight corner voxels' gradients of one sample (docs/DATAPATH.md "The
// gradient on the grid": central differences, the neighbour's index clamped
// to the volume) from the 32 voxels around the sample's cell that the voxel
// cache delivers: the 2 x 2 x 2 corners and, on each axis, the two voxels
// beyond them. The cache reads every voxel at a clamped index:
//
//   core_i  corner (a, b, c) at index a + 2b + 4c: (x_a, y_b, z_c) with
//           x_0 = x0, x_1 = min(x0 + 1, Nx - 1) (y, z alike)
//   xm_i    (max(x0 - 1, 0),      y_b, z_c) at index b + 2c
//   xp_i    (min(x0 + 2, Nx - 1), y_b, z_c) at index b + 2c
//   ym_i, yp_i  (x_a, max(y0 - 1, 0) / min(y0 + 2, Ny - 1), z_c) at a + 2c
//   zm_i, zp_i  (x_a, y_b, max(z0 - 1, 0) / min(z0 + 2, Nz - 1)) at a + 2b
//   last_i  per axis, x0 == Nx - 1 (then x_1 = x_0, and its gradient is
//           x_0's: the one-sided difference at the border)
//
// Gx(x_0) = vol(x_1) - vol(xm); Gx(x_1) = vol(xp) - vol(x_0), or x_0's
// gradient where last. Combinational. Output: corner k's component
// c (x, y, z) at [(3k + c) GW +: GW], GW = VoxWidth + 1 bits signed.
module vrc_rc_cdiff #(
  parameter int VoxWidth = 16,
  localparam int GW = VoxWidth + 1
) (
  input  logic [8*VoxWidth-1:0] core_i,
  input  logic [4*VoxWidth-1:0] xm_i,
  input  logic [4*VoxWidth-1:0] xp_i,
  input  logic [4*VoxWidth-1:0] ym_i,
  input  logic [4*VoxWidth-1:0] yp_i,
  input  logic [4*VoxWidth-1:0] zm_i,
  input  logic [4*VoxWidth-1:0] zp_i,
  input  logic [2:0]            last_i,
  output logic [24*GW-1:0]      grad_o
);
  for (genvar k = 0; k < 8; k++) begin : g_corner
    localparam int A = k & 1, B = (k >> 1) & 1, C = (k >> 2) & 1;
    // The corner's neighbours' indices on each axis, and its partner's.
    localparam int KX0 = k & ~1, KX1 = k | 1;   // (0, b, c), (1, b, c)
    localparam int KY0 = k & ~2, KY1 = k | 2;
    localparam int KZ0 = k & ~4, KZ1 = k | 4;
    localparam int FX = B + 2 * C, FY = A + 2 * C, FZ = A + 2 * B;

    logic [VoxWidth-1:0] px, mx, py, my, pz, mz;  // plus and minus neighbours
    always_comb begin
      if (A == 0 || last_i[0]) begin
        px = core_i[KX1*VoxWidth +: VoxWidth];
        mx = xm_i[FX*VoxWidth +: VoxWidth];
      end else begin
        px = xp_i[FX*VoxWidth +: VoxWidth];
        mx = core_i[KX0*VoxWidth +: VoxWidth];
      end
      if (B == 0 || last_i[1]) begin
        py = core_i[KY1*VoxWidth +: VoxWidth];
        my = ym_i[FY*VoxWidth +: VoxWidth];
      end else begin
        py = yp_i[FY*VoxWidth +: VoxWidth];
        my = core_i[KY0*VoxWidth +: VoxWidth];
      end
      if (C == 0 || last_i[2]) begin
        pz = core_i[KZ1*VoxWidth +: VoxWidth];
        mz = zm_i[FZ*VoxWidth +: VoxWidth];
      end else begin
        pz = zp_i[FZ*VoxWidth +: VoxWidth];
        mz = core_i[KZ0*VoxWidth +: VoxWidth];
      end
    end
    assign grad_o[(3*k+0)*GW +: GW] = {1'b0, px} - {1'b0, mx};
    assign grad_o[(3*k+1)*GW +: GW] = {1'b0, py} - {1'b0, my};
    assign grad_o[(3*k+2)*GW +: GW] = {1'b0, pz} - {1'b0, mz};
  end
endmodule : vrc_rc_cdiff
