# SPDX-License-Identifier: MIT
# The register map: rtl/vrc_pkg.sv, and the C++ header rtl/vrc_pkg.h that
# scripts/gen_regmap.py generates from it into the build tree, for the
# driver (host/driver/) and the boards (sim/). vrc_regmap carries it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(VRC_REGMAP_H ${PROJECT_BINARY_DIR}/generated/rtl/vrc_pkg.h)
add_custom_command(
  OUTPUT ${VRC_REGMAP_H}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated/rtl
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/gen_regmap.py
          ${CMAKE_CURRENT_SOURCE_DIR}/vrc_pkg.sv ${VRC_REGMAP_H}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vrc_pkg.sv ${PROJECT_SOURCE_DIR}/scripts/gen_regmap.py
  COMMENT "Generating rtl/vrc_pkg.h from rtl/vrc_pkg.sv"
  VERBATIM)
# The ray-casting core's registers (rtl/raycast/vrc_rc_pkg.sv), the same way.
set(VRC_RC_REGMAP_H ${PROJECT_BINARY_DIR}/generated/rtl/vrc_rc_pkg.h)
add_custom_command(
  OUTPUT ${VRC_RC_REGMAP_H}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated/rtl
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/gen_regmap.py
          ${CMAKE_CURRENT_SOURCE_DIR}/raycast/vrc_rc_pkg.sv ${VRC_RC_REGMAP_H}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/raycast/vrc_rc_pkg.sv ${PROJECT_SOURCE_DIR}/scripts/gen_regmap.py
  COMMENT "Generating rtl/vrc_rc_pkg.h from rtl/raycast/vrc_rc_pkg.sv"
  VERBATIM)
add_custom_target(vrc_regmap_h DEPENDS ${VRC_REGMAP_H} ${VRC_RC_REGMAP_H})
add_library(vrc_regmap INTERFACE)
target_include_directories(vrc_regmap INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                           ${VRC_INCLUDE_INTERFACE})
add_dependencies(vrc_regmap vrc_regmap_h)
