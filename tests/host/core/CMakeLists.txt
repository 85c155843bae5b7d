# SPDX-License-Identifier: MIT
# host/core: the contract model, volumes, geometry, map tables, skipping's
# min-max blocks, the thread pool.
vrc_test(core_tests
  SOURCES datapath_test.cc volume_test.cc geometry_test.cc map_table_test.cc
          empty_space_test.cc thread_pool_test.cc strings_test.cc
  LIBS vrc_core)
# Any view direction's geometry and resampling (docs/DATAPATH.md, issue 17).
vrc_test(view_tests SOURCES view_test.cc view_world_test.cc view_skip_test.cc LIBS vrc_core)
