# SPDX-License-Identifier: MIT
# Runs of several processes: an MPI job's ranks (Open MPI), or one process
# when vrc is built without MPI. Core, io, engines.
add_library(vrc_parallel STATIC agree.cc split_render.cc comm_launch.cc sweep.cc regress.cc regress_case.cc
            regress_coverage.cc)
target_link_libraries(vrc_parallel PUBLIC vrc_core vrc_io vrc_engines nlohmann_json::nlohmann_json)
if(VRC_WITH_MPI)
  target_sources(vrc_parallel PRIVATE comm_mpi.cc)
  target_link_libraries(vrc_parallel PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vrc_parallel PUBLIC VRC_WITH_MPI=1)
else()
  target_sources(vrc_parallel PRIVATE comm_single.cc)
endif()
vrc_warnings(vrc_parallel)
# --coverage merges with the verilator_coverage of the Verilator that built the
# models (their coverage files are its format), else the one on PATH.
get_filename_component(_vrc_vbin_dir "${VRC_VERILATOR_REAL_BIN}" DIRECTORY)
find_program(VRC_VERILATOR_COVERAGE verilator_coverage HINTS ${_vrc_vbin_dir} NO_DEFAULT_PATH)
set(_vrc_vcov verilator_coverage)
if(VRC_VERILATOR_COVERAGE)
  set(_vrc_vcov ${VRC_VERILATOR_COVERAGE})
endif()
set_property(SOURCE regress_coverage.cc APPEND PROPERTY COMPILE_DEFINITIONS
             VRC_VERILATOR_COVERAGE="${_vrc_vcov}")
