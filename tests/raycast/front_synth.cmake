# SPDX-License-Identifier: MIT
# Yosys generic `synth` of each block of the ray-casting front end
# (rtl/raycast/vrc_rc_front.f): fails on any warning, any latch, and any
# problem `check` finds; the cell counts go to the log.
file(STRINGS ${RTL_DIR}/raycast/vrc_rc_front.f lines)
set(sources)
foreach(line ${lines})
  if(line MATCHES "^raycast/")
    list(APPEND sources ${RTL_DIR}/${line})
  endif()
endforeach()
string(REPLACE ";" " " sources "${sources}")
foreach(top vrc_rc_raygen vrc_rc_interp vrc_rc_gradient)
  set(log ${OUT_DIR}/synth_${top}.log)
  string(CONCAT script "read_verilog -sv ${sources}; hierarchy -check -top ${top}; "
             "synth -flatten -top ${top}; check -assert; "
             "select -assert-none t:$dlatch t:$adlatch t:$dlatchsr t:$_DLATCH_* t:$_DLATCHSR_*; "
             "stat")
  execute_process(COMMAND ${YOSYS} -l ${log} -q -p "${script}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  file(READ ${log} text)
  string(REGEX MATCHALL "[^\n]*[Ww]arning[^\n]*" warnings "${text}")
  string(REGEX MATCHALL "[^\n]*Latch inferred[^\n]*" latches "${text}")
  if(NOT rc EQUAL 0 OR warnings OR latches)
    message(FATAL_ERROR "yosys synth ${top}: FAILED (rc ${rc}; see ${log})\n"
                        "${out}${err}\n${warnings}\n${latches}")
  endif()
  string(REGEX MATCH "Number of cells:[ ]*[0-9]+" cells "${text}")
  message("yosys synth ${top}: no latches, no warnings (${cells})")
endforeach()
