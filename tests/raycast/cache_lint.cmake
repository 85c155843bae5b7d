# SPDX-License-Identifier: MIT
# `verilator --lint-only -Wall` of the voxel cache's blocks (rtl/raycast/
# vrc_rc_cache_files.f, waivers in rtl/vrc.vlt): each block as its top, with
# and without the assertions, at the default and the smallest sizes. Any
# message at all fails.
file(STRINGS ${RTL_DIR}/raycast/vrc_rc_cache_files.f files)
set(sources ${RTL_DIR}/vrc.vlt)
foreach(f ${files})
  list(APPEND sources ${RTL_DIR}/raycast/${f})
endforeach()

set(failed 0)
function(lint label)
  execute_process(COMMAND ${VERILATOR} --lint-only -Wall ${ARGN} ${sources}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  # Verilator 5.050 reports its statistics ("- V e r i l a t i o n   R e p
  # o r t", "- Verilator: ...") even for --lint-only: they are not messages.
  string(REGEX REPLACE "- (V e r i l a t i o n|Verilator:)[^\n]*\n?" "" out "${out}")
  string(REGEX REPLACE "- (V e r i l a t i o n|Verilator:)[^\n]*\n?" "" err "${err}")
  if(NOT rc EQUAL 0 OR NOT "${out}${err}" STREQUAL "")
    message("lint ${label}: FAILED (rc ${rc})\n${out}${err}")
    set(failed 1 PARENT_SCOPE)
  else()
    message("lint ${label}: clean")
  endif()
endfunction()

foreach(assert "" "--assert;+define+VRC_ASSERT")
  lint("vrc_rc_cache ${assert}" --top-module vrc_rc_cache ${assert})
  lint("vrc_rc_cache L=2 ${assert}" --top-module vrc_rc_cache -GLX=2 -GLY=2 -GLZ=2 ${assert})
  lint("vrc_rc_cache CoordWidth=10 ${assert}" --top-module vrc_rc_cache -GCoordWidth=10
       -GLX=4 ${assert})
  lint("vrc_rc_cache_occ OB=4 ${assert}" --top-module vrc_rc_cache_occ -GOB=4 ${assert})
  lint("vrc_rc_cache_occ OB=5 ${assert}" --top-module vrc_rc_cache_occ -GOB=5 ${assert})
endforeach()
if(failed)
  message(FATAL_ERROR "verilator lint found warnings")
endif()
