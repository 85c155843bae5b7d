# host/core: the contract model, volumes, geometry, map tables, skipping's
# min-max blocks, the thread pool.
vrc_test(core_tests
  SOURCES datapath_test.cc volume_test.cc geometry_test.cc map_table_test.cc
          empty_space_test.cc thread_pool_test.cc
  LIBS vrc_core)
