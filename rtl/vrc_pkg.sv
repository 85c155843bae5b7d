// SPDX-License-Identifier: MIT
// The coprocessor's register map, written once (docs/REGISTERS.md): the bus
// registers of the three cores as word indices of the register page (byte
// offset = 4 x index), the pages and windows of the 20-bit bus address, the
// STATUS bits, the ID word, and ONE. The C++ header rtl/vrc_pkg.h is
// generated from this file at build time (scripts/gen_regmap.py), so every
// `localparam` here is a literal that script can read.
package vrc_pkg;
  // Registers of the single core (vrc_bus_if); the interleaved core has the
  // same ones and adds REG_SLOT.
  localparam logic [5:0] REG_ID         = 6'h00;  // RO magic, version, B
  localparam logic [5:0] REG_CTRL       = 6'h01;  // RW bit 0: rounding nearest
  localparam logic [5:0] REG_STATUS     = 6'h02;  // RO the STATUS_* bits
  localparam logic [5:0] REG_CLEAR      = 6'h03;  // WO any value: clear
  localparam logic [5:0] REG_VOXEL      = 6'h04;  // WO bits 15:0: one sample
  localparam logic [5:0] REG_ACC_PACKED = 6'h05;  // RO top 8 bits of A, R, G, B
  localparam logic [5:0] REG_ACC_RG     = 6'h06;  // RO Cr << 16 | Cg
  localparam logic [5:0] REG_ACC_BA     = 6'h07;  // RO Cb << 16 | A
  localparam logic [5:0] REG_SAMPLES    = 6'h08;  // RO samples since clear
  localparam logic [5:0] REG_SLOT       = 6'h09;  // RW interleaved: the slot VOXEL, ACC_* act on

  // The interleaved core's pages (bus address bits 9:8 below the window).
  localparam logic [1:0] IL_PAGE_REGS  = 2'd0;  // the registers above
  localparam logic [1:0] IL_PAGE_VOXEL = 2'd1;  // VOXEL of slot i at word i
  localparam logic [1:0] IL_PAGE_ACC   = 2'd2;  // ACC_RG, ACC_BA of slot i at words 2i, 2i + 1
  localparam logic [1:0] IL_PAGE_CLEAR = 2'd3;  // write: clear slot i; read: its ACC_PACKED

  // Registers of the improved core (vrc_imp_bus_if) that differ from the
  // single core's (ID, CTRL, STATUS, ACC_RG, ACC_BA and SAMPLES are shared).
  localparam logic [5:0] IMP_REG_START   = 6'h03;  // WO bits 14:0: first pixel; starts the rays
  localparam logic [5:0] IMP_REG_RAY_LEN = 6'h04;  // RW samples a ray
  localparam logic [5:0] IMP_REG_PIXEL   = 6'h09;  // RO the pixel being composited
  localparam logic [5:0] IMP_REG_VOXEL1  = 6'h0a;  // WO bits 15:0: one voxel into the FIFO
  // The improved core's shading stage and MIP modes (docs/REGISTERS.md, "Shading").
  localparam logic [5:0] IMP_REG_SHADE     = 6'h0b;  // RW the IMP_SHADE_* bits
  localparam logic [5:0] IMP_REG_MODE      = 6'h0c;  // RW bits 1:0: an IMP_MODE_* value
  localparam logic [5:0] IMP_REG_GOPAC     = 6'h0d;  // WO bits 15:8 M, 7:0 Fg (above 128: 128)
  localparam logic [5:0] IMP_REG_REFL_ZERO = 6'h0e;  // RW bits 15:0: reflectance entry 16384

  // IMP_REG_SHADE bits: which tables a shaded sample reads.
  localparam int IMP_SHADE_REFLECT = 0;  // Fd, Fs from the reflectance map (else 128, 0)
  localparam int IMP_SHADE_GOPAC   = 1;  // Fg from the gradient-opacity table (else 128)
  // IMP_REG_MODE values.
  localparam logic [1:0] IMP_MODE_COMPOSITE = 2'd0;
  localparam logic [1:0] IMP_MODE_MIP       = 2'd1;
  localparam logic [1:0] IMP_MODE_MINIP     = 2'd2;

  // STATUS bits of the single and interleaved cores.
  localparam int STATUS_PENDING   = 0;  // a sample in flight
  localparam int STATUS_SATURATED = 1;  // a colour clamped since the last clear (sticky)
  localparam int STATUS_OPAQUE    = 2;  // A == ONE
  localparam int STATUS_WIN_BUSY  = 3;  // the SRAM window busy
  // STATUS bits of the improved core.
  localparam int IMP_STATUS_BUSY      = 0;  // rays in flight
  localparam int IMP_STATUS_FIFO_FULL = 1;  // the voxel FIFO full
  localparam int IMP_STATUS_WIN_BUSY  = 2;  // the SRAM window busy

  // ID: magic [31:16], version [15:8], log2 of the slots [7:5] (interleaved),
  // the accumulator width B [4:0].
  localparam logic [15:0] ID_MAGIC       = 16'h5652;  // "VR"
  localparam logic [7:0]  ID_VERSION     = 8'h01;     // the single and interleaved cores
  localparam logic [7:0]  IMP_ID_VERSION = 8'h02;     // the improved board

  // Windows of the 20-bit bus address (byte addresses).
  localparam logic [19:0] SRAM_WINDOW    = 20'h80000;  // single, interleaved: SRAM word i at + 4i
  localparam logic [19:0] IMP_FIFO       = 20'h40000;  // improved: the voxel FIFO
  localparam logic [19:0] IMP_FIFO_SHADED = 20'h60000;  // improved: shaded samples, two words each
  localparam logic [19:0] IMP_WINDOW_A   = 20'h80000;  // improved: SRAM bank A
  localparam logic [19:0] IMP_WINDOW_B   = 20'hc0000;  // improved: SRAM bank B
  localparam logic [19:0] IMP_WINDOW_REFL = 20'hf8000;  // improved: bank B word 0x1c000, the reflectance map

  // Pixels an improved pass may have: bank B holds 4 words a pixel, 8 in
  // MIP/MinIP (R, G, B, A, m, 0), and a shading pass leaves bank B's top
  // 16K words (0x1c000..) to the reflectance map.
  localparam int IMP_PIXELS        = 32768;
  localparam int IMP_PIXELS_SHADED = 28672;
  localparam int IMP_PIXELS_MIP    = 16384;

  // ONE, full opacity, of a width-bit accumulator: 2^(width - 1)
  // (docs/DATAPATH.md). A function, since the width is each module's
  // parameter: `localparam logic [31:0] One32 = vrc_pkg::one(AccWidth);`.
  function automatic logic [31:0] one(input int width);
    one = 32'd1 << (width - 1);
  endfunction
endpackage : vrc_pkg
