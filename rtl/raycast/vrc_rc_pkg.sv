// SPDX-License-Identifier: MIT
// The ray-casting core's register map (rtl/raycast/vrc_rc_top.sv,
// docs/BOARD.md "--core raycast"), written once: word indices of the
// register page (byte offset = 4 x index), the windows of the 20-bit bus
// address, the STATUS bits and the ID's version. ID and STATUS sit at the
// single core's indices (rtl/vrc_pkg.sv REG_ID, REG_STATUS) and ID's magic
// is ID_MAGIC. The C++ header rtl/vrc_rc_pkg.h is generated from this file
// (scripts/gen_regmap.py), so every `localparam` is a literal it can read.
package vrc_rc_pkg;
  localparam logic [5:0] RC_REG_ID       = 6'h00;  // RO magic, version 3, B
  localparam logic [5:0] RC_REG_CTRL     = 6'h01;  // RW bit 0 rounding nearest, bit 1 skipping
  localparam logic [5:0] RC_REG_STATUS   = 6'h02;  // RO the RC_STATUS_* bits; write 1: clear a sticky one
  localparam logic [5:0] RC_REG_START    = 6'h03;  // WO any value: start a frame
  localparam logic [5:0] RC_REG_STOP_AT  = 6'h04;  // RW bits 16:0: a ray stops once A >= this
  localparam logic [5:0] RC_REG_SIZE     = 6'h05;  // RW bits 14:0 W, 30:16 H
  localparam logic [5:0] RC_REG_DIM_X    = 6'h06;  // RW bits 9:0: N on x (DIM_Y, DIM_Z follow)
  localparam logic [5:0] RC_REG_BOX_X    = 6'h09;  // RW bits 15:0 lo, 31:16 hi (inclusive) on x (y, z follow)
  localparam logic [5:0] RC_REG_U_X      = 6'h0c;  // RW bits 17:0 signed: Ux (Uy, Uz, Vx .. Dz follow)
  localparam logic [5:0] RC_REG_U_LO     = 6'h15;  // RW bits 19:0 signed (V_LO, K_LO, K_HI follow)
  localparam logic [5:0] RC_REG_UPLOAD   = 6'h19;  // RW bits 23:0: the next burst's SDRAM word (a multiple of 8)
  localparam logic [5:0] RC_REG_CYCLES   = 6'h1a;  // RO clocks of the last frame
  localparam logic [5:0] RC_REG_SAMPLES  = 6'h1b;  // RO samples composited in the last frame
  localparam logic [5:0] RC_REG_MISSES   = 6'h1c;  // RO cells that missed the voxel cache
  localparam logic [5:0] RC_REG_BURSTS   = 6'h1d;  // RO bursts the cache read from SDRAM
  localparam logic [5:0] RC_REG_BEATS    = 6'h1e;  // RO ray generator beats taken
  localparam logic [5:0] RC_REG_WAIT     = 6'h1f;  // RO STATUS, once no frame runs (waits: the frame's interrupt)
  localparam logic [5:0] RC_REG_SHADE    = 6'h20;  // RW bit 0 reflectance map, 1 gradient opacity, 3:2 mode, 4 values, 12:8 r
  localparam logic [5:0] RC_REG_REFL_ZERO = 6'h21;  // RW bits 15:0: reflectance entry 16384 (a zero gradient)

  // SHADE fields.
  localparam int RC_SHADE_REFL   = 0;  // a shaded sample takes Fd, Fs from the reflectance map (else 128, 0)
  localparam int RC_SHADE_GOP    = 1;  // it takes Fg from the gradient-opacity table (else 128)
  localparam int RC_SHADE_MODE   = 2;  // bits 3:2: 0 composite, 1 MIP, 2 MinIP (3 refused)
  localparam int RC_SHADE_VALUES = 4;  // MIP / MinIP: each ray's m into the SRAM after the image
  localparam int RC_SHADE_BITS   = 8;  // bits 12:8: the data's r, 8 .. 16 (the magnitude index's shift)

  // STATUS bits (write 1 to DONE, PROTO_ERR, CACHE_ERR or SDRAM_ERR: clear it).
  localparam int RC_STATUS_BUSY      = 0;  // a frame runs
  localparam int RC_STATUS_DONE      = 1;  // a frame has ended since the last clear (sticky)
  localparam int RC_STATUS_PROTO_ERR = 2;  // an access refused, nothing changed (sticky)
  localparam int RC_STATUS_INIT_DONE = 3;  // the SDRAM is powered up
  localparam int RC_STATUS_CACHE_ERR = 4;  // the voxel cache's error (sticky)
  localparam int RC_STATUS_SDRAM_ERR = 5;  // the SDRAM controller's protocol error (sticky)
  localparam int RC_STATUS_UPLOADING = 6;  // a burst of the upload not yet taken by the SDRAM

  localparam logic [7:0]  RC_ID_VERSION = 8'h03;       // the ray-casting core
  localparam logic [19:0] RC_GOPAC      = 20'h10000;   // gradient-opacity entry M at + 4M (bits 7:0), 256 entries
  localparam logic [19:0] RC_OCC        = 20'h20000;   // occupancy word w at + 4w (bits 15:0)
  localparam logic [19:0] RC_UPLOAD     = 20'h40000;   // the volume upload: two SDRAM words a bus word
  localparam logic [19:0] RC_WINDOW     = 20'h80000;   // SRAM word a ({bank A, bank B}) at + 4a
  localparam logic [19:0] RC_IMAGE      = 20'hc0000;   // pixel p: {R, G} at + 8p, {B, A} at + 8p + 4
  localparam int RC_SRAM_WORDS  = 131072;  // SRAM words of 32 bits (both banks)
  localparam int RC_IMAGE_WORD  = 65536;   // the SRAM word of pixel 0 (the table below it)
  localparam int RC_PIXELS      = 32768;   // the image's most pixels
  localparam int RC_REFL_WORD   = 122880;  // the reflectance map's SRAM word (0x1e000): entries 2k ({A}), 2k + 1 ({B}) at + k
  localparam int RC_PIXELS_SHADED = 28672;  // the image's most pixels with the reflectance map (below RC_REFL_WORD)
  localparam int RC_PIXELS_VALUES = 26214;  // with the values: m of pixel p at word RC_IMAGE_WORD + 2 n + p / 2 ({A} even p)
  localparam int RC_OCC_WORDS   = 2048;    // occupancy map words (OB = 5: up to 256 voxels an axis)
  localparam int RC_MAX_DIM     = 256;     // the largest volume side the occupancy map covers
endpackage : vrc_rc_pkg
