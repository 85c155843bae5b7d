# SPDX-License-Identifier: MIT
# The include folders of the Verilated models, the same whatever widths a
# build has: verilate() gives its library (and, PUBLIC, whatever links it)
# one -I a model, so adding widths to a build would change the compile line
# of every model and board already built, and make test, adding the widths
# make demo's first build left out, would compile them all again. Instead
# each model library lists the folders of every model vrc can have (widths
# 8 to 16, plus any other one built), built or not: a folder that
# is not there is nothing to the compiler.

# vrc_model_include_dirs(var): every model folder, in one fixed order.
function(vrc_model_include_dirs var)
  set(_widths 8 9 10 11 12 13 14 15 16)
  foreach(w ${VRC_RTL_WIDTHS})
    if(NOT w IN_LIST _widths)
      list(APPEND _widths ${w})
    endif()
  endforeach()
  set(_sim ${PROJECT_BINARY_DIR}/sim/CMakeFiles)
  set(_dirs)
  foreach(w ${_widths})
    foreach(p Vvrc_top_chk_b Vvrc_top_b Vvrc_top_il_chk_b Vvrc_top_il_b Vvrc_imp_top_chk_b)
      list(APPEND _dirs ${_sim}/vrc_sim_models.dir/${p}${w}.dir)
    endforeach()
    list(APPEND _dirs ${_sim}/vrc_sim_cov_models.dir/Vvrc_top_cov_b${w}.dir)
    list(APPEND _dirs ${PROJECT_BINARY_DIR}/sim/systemc/CMakeFiles/vrc_sc_models.dir/Vvrc_imp_top_b${w}.dir)
  endforeach()
  set(${var} ${_dirs} PARENT_SCOPE)
endfunction()

# vrc_fix_model_includes(target): the target's own and its interface's model
# folders replaced by the fixed list, where the first of them was; the
# interface's as build-tree only ($<BUILD_INTERFACE:...>: an installed
# vrc::board includes none of them, sim/board.h names no Verilated type).
function(vrc_fix_model_includes target)
  vrc_model_include_dirs(_fixed)
  foreach(prop INCLUDE_DIRECTORIES INTERFACE_INCLUDE_DIRECTORIES)
    get_target_property(_incs ${target} ${prop})
    if(NOT _incs)
      set(_incs)
    endif()
    set(_out)
    set(_placed FALSE)
    foreach(dir ${_incs})
      if(dir MATCHES "/CMakeFiles/vrc_[a-z_]+\\.dir/V[A-Za-z0-9_]+\\.dir>?$")
        if(NOT _placed)
          list(APPEND _out ${_fixed})
          set(_placed TRUE)
        endif()
      else()
        list(APPEND _out ${dir})
      endif()
    endforeach()
    if(NOT _placed)
      list(APPEND _out ${_fixed})
    endif()
    if(prop STREQUAL "INTERFACE_INCLUDE_DIRECTORIES")
      set(_wrapped)
      foreach(dir ${_out})
        if(dir MATCHES "^\\$<")
          list(APPEND _wrapped "${dir}")
        else()
          list(APPEND _wrapped "$<BUILD_INTERFACE:${dir}>")
        endif()
      endforeach()
      set(_out ${_wrapped})
    endif()
    set_property(TARGET ${target} PROPERTY ${prop} ${_out})
  endforeach()
endfunction()
