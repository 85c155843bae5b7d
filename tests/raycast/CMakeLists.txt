# SPDX-License-Identifier: MIT
# The ray-casting core's blocks (rtl/raycast/), each verilated alone.
include(${CMAKE_CURRENT_SOURCE_DIR}/cache.cmake)
