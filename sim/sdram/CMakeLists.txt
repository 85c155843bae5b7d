# SPDX-License-Identifier: MIT
# The board SDRAM's chip model and protocol checker (MT48LC16M16A2-7E).
add_library(vrc_sdram STATIC sdram.cc sdram_ctrl_model.cc)
target_include_directories(vrc_sdram PUBLIC ${PROJECT_SOURCE_DIR})
vrc_warnings(vrc_sdram)
