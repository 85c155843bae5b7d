# The bottom layer: the datapath contract, volumes, map tables, geometry, the
# thread pool and safe saves. Links nothing else of host/.
add_library(vrc_core STATIC
  atomic_file.cc
  auto_map.cc
  datapath.cc
  empty_space.cc
  geometry.cc
  map_table.cc
  orientation.cc
  progress.cc
  thread_pool.cc
  view.cc
  view_rays.cc
  view_fit.cc
  volume.cc
)
target_link_libraries(vrc_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE ZLIB::ZLIB)
vrc_warnings(vrc_core)
