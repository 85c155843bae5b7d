// SPDX-License-Identifier: MIT
// The board SDRAM's controller alone (scripts/lint.sh checks it as its own top),
// with its protocol checker (instantiated under VRC_ASSERT).
vrc_rc_sdram_check.sv
vrc_rc_sdram.sv
