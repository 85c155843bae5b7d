# SPDX-License-Identifier: MIT
# The bottom layer: the datapath contract, volumes, map tables, geometry, the
# thread pool and safe saves. Links nothing else of host/.
add_library(vrc_core STATIC
  atomic_file.cc
  auto_map.cc
  value_mapping.cc
  datapath.cc
  empty_space.cc
  geometry.cc
  gradient_volume.cc
  json_stamp.cc
  map_table.cc
  option_range.cc
  shade_options.cc
  orientation.cc
  progress.cc
  shade.cc
  strings.cc
  subprocess.cc
  thread_pool.cc
  view.cc
  view_rays.cc
  view_fit.cc
  view_world.cc
  volume.cc
  volume_layout.cc
)
target_include_directories(vrc_core PUBLIC ${VRC_INCLUDE_INTERFACE})
target_compile_features(vrc_core PUBLIC cxx_std_17)
target_link_libraries(vrc_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE ZLIB::ZLIB)
# The version every JSON output carries (json_stamp.h).
set_source_files_properties(json_stamp.cc PROPERTIES
                            COMPILE_DEFINITIONS VRC_PROJECT_VERSION="${PROJECT_VERSION}")
vrc_warnings(vrc_core)
