// SPDX-License-Identifier: MIT
// The board SDRAM's controller alone (scripts/lint.sh checks it as its own top).
vrc_rc_sdram.sv
