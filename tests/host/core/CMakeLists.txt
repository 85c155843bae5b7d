# SPDX-License-Identifier: MIT
# host/core: the contract model, volumes, geometry, map tables, skipping's
# min-max blocks, the thread pool.
vrc_test(core_tests
  SOURCES datapath_test.cc volume_test.cc geometry_test.cc map_table_test.cc
          empty_space_test.cc thread_pool_test.cc strings_test.cc
  LIBS vrc_core)
# Any view direction's geometry and resampling (docs/DATAPATH.md, issue 17).
vrc_test(view_tests SOURCES view_test.cc view_world_test.cc view_skip_test.cc LIBS vrc_core)
# Shading by lookup tables and MIP (docs/DATAPATH.md "Shading", issue 28).
vrc_test(shade_tests SOURCES shade_test.cc LIBS vrc_core)
# The shading options every front end parses (issue 28, host/core/shade_options.h).
vrc_test(shade_options_tests SOURCES shade_options_test.cc LIBS vrc_core)
