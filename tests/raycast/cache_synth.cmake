# SPDX-License-Identifier: MIT
# Yosys synthesis of the voxel cache and the occupancy map: generic `synth`
# and `synth_ice40` (the UP5K's block RAMs: the cache's banks and tags must
# map to SB_RAM40_4K). Fails on any warning, any latch, any problem `check`
# finds; the iCE40 statistics go to OUT_DIR/raycast_cache_ice40.log.
file(STRINGS ${RTL_DIR}/raycast/vrc_rc_cache_files.f files)
set(sources)
foreach(f ${files})
  list(APPEND sources ${RTL_DIR}/raycast/${f})
endforeach()
string(REPLACE ";" " " sources "${sources}")

foreach(top vrc_rc_cache vrc_rc_cache_occ)
  foreach(flow "synth -top ${top}" "synth_ice40 -top ${top}")
    string(REGEX REPLACE " .*" "" kind "${flow}")
    set(log ${OUT_DIR}/raycast_${top}_${kind}.log)
    string(CONCAT script "read_verilog -sv ${sources}; ${flow}; check -assert; "
               "select -assert-none t:$dlatch t:$adlatch t:$dlatchsr t:$_DLATCH_* t:$_DLATCHSR_*; "
               "stat")
    execute_process(COMMAND ${YOSYS} -l ${log} -q -p "${script}"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    file(READ ${log} text)
    # ABC's "The network is combinational" notes a cone without registers
    # (scripts/lint.sh says why it is not a warning about the design).
    string(REGEX REPLACE "ABC: Warning: The network is combinational[^\n]*" "" text_w "${text}")
    string(REGEX MATCHALL "[^\n]*[Ww]arning[^\n]*" warnings "${text_w}")
    string(REGEX MATCHALL "[^\n]*Latch inferred[^\n]*" latches "${text}")
    if(NOT rc EQUAL 0 OR warnings OR latches)
      message(FATAL_ERROR "yosys ${kind} ${top}: FAILED (rc ${rc}; see ${log})\n"
                          "${out}${err}\n${warnings}\n${latches}")
    endif()
    string(REGEX MATCH "SB_RAM40_4K +[0-9]+" rams "${text}")
    message("yosys ${kind} ${top}: no latches, no warnings ${rams}")
  endforeach()
endforeach()
