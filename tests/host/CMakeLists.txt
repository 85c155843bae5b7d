# SPDX-License-Identifier: MIT
# The host's suites, a folder a layer as host/ is: each executable links only
# the library of its layer (and io's volumes and the software engine as
# fixtures), so an importer test links no Verilated model.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(driver)
add_subdirectory(engines)
add_subdirectory(engines/software)
add_subdirectory(engines/rtl)
add_subdirectory(analysis)
add_subdirectory(parallel)
add_subdirectory(cli)
if(VRC_BUILD_VIEWER)
  add_subdirectory(serve)
endif()
if(VRC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
