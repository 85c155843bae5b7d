# SPDX-License-Identifier: MIT
# The voxel cache and the occupancy map (rtl/raycast/vrc_rc_cache*.sv) and the
# host's volume layout (host/core/volume_layout.h): docs/RAYCAST.md "Volume
# layout and voxel cache".
file(STRINGS ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_cache_files.f _vrc_rc_cache_files)
set(_vrc_rc_cache_sources ${PROJECT_SOURCE_DIR}/rtl/vrc.vlt)
foreach(f ${_vrc_rc_cache_files})
  list(APPEND _vrc_rc_cache_sources ${PROJECT_SOURCE_DIR}/rtl/raycast/${f})
endforeach()
add_library(vrc_rc_cache_models STATIC)
# The default cache (512 lines) and a small one (64 lines) whose conflicts
# a short random stream reaches.
verilate(vrc_rc_cache_models SOURCES ${_vrc_rc_cache_sources} TOP_MODULE vrc_rc_cache
         PREFIX Vrc_cache VERILATOR_ARGS ${VRC_VERILATOR_ARGS})
verilate(vrc_rc_cache_models SOURCES ${_vrc_rc_cache_sources} TOP_MODULE vrc_rc_cache
         PREFIX Vrc_cache_small
         VERILATOR_ARGS ${VRC_VERILATOR_ARGS} -GLX=2 -GLY=2 -GLZ=2)
# The non-blocking cache of the wired core (vrc_rc_cache_nb.sv), both sizes.
verilate(vrc_rc_cache_models
         SOURCES ${_vrc_rc_cache_sources} ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_cache_nb.sv
         TOP_MODULE vrc_rc_cache_nb PREFIX Vrc_cache_nb VERILATOR_ARGS ${VRC_VERILATOR_ARGS})
verilate(vrc_rc_cache_models
         SOURCES ${_vrc_rc_cache_sources} ${PROJECT_SOURCE_DIR}/rtl/raycast/vrc_rc_cache_nb.sv
         TOP_MODULE vrc_rc_cache_nb PREFIX Vrc_cache_nb_small
         VERILATOR_ARGS ${VRC_VERILATOR_ARGS} -GLX=2 -GLY=2 -GLZ=2)
verilate(vrc_rc_cache_models SOURCES ${_vrc_rc_cache_sources} TOP_MODULE vrc_rc_cache_occ
         PREFIX Vrc_cache_occ VERILATOR_ARGS ${VRC_VERILATOR_ARGS} -GOB=4)
target_link_libraries(vrc_rc_cache_models PUBLIC Threads::Threads)
set_target_properties(vrc_rc_cache_models PROPERTIES SYSTEM ON)

vrc_test(raycast_cache_tests
  SOURCES layout_test.cc cache_test.cc cache_bound_test.cc cache_timing_test.cc
  LIBS vrc_rc_cache_models vrc_core vrc_sdram)
# The walnut's ray orders (the real volumes `make data` fetches).
vrc_test(raycast_cache_data_tests SOURCES cache_walnut_test.cc
  LIBS vrc_rc_cache_models vrc_io vrc_core LABELS data)

# Lint (-Wall, every block as top, with and without the assertions) and
# Yosys synthesis (generic and iCE40) of the cache's blocks.
add_test(NAME raycast_cache_lint
         COMMAND ${CMAKE_COMMAND} -DVERILATOR=${VRC_VERILATOR}
                 -DRTL_DIR=${PROJECT_SOURCE_DIR}/rtl -P ${CMAKE_CURRENT_SOURCE_DIR}/cache_lint.cmake)
add_test(NAME raycast_cache_synth
         COMMAND ${CMAKE_COMMAND} -DYOSYS=${VRC_YOSYS} -DRTL_DIR=${PROJECT_SOURCE_DIR}/rtl
                 -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cache_synth.cmake)
set_tests_properties(raycast_cache_lint raycast_cache_synth PROPERTIES LABELS "lint")
