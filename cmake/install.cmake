# SPDX-License-Identifier: MIT
# What `cmake --install` and `make package` put where. The installed tree is
# relocatable: nothing in it names the prefix or the build folder it came
# from (image_io.cc finds the OpenImageIO module relative to the executable).

# The command and what it uses at run time.
install(TARGETS vrc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(VRC_HAVE_OIIO)
  install(TARGETS vrc_image_oiio LIBRARY DESTINATION ${VRC_INSTALL_PKGLIBDIR})
endif()
# The Python module, where Debian's python3 looks (VRC_INSTALL_PYTHONDIR); it
# finds the OpenImageIO module above relative to itself.
if(VRC_BUILD_PYTHON)
  install(TARGETS vrc_python LIBRARY DESTINATION ${VRC_INSTALL_PYTHONDIR})
endif()
# `vrc compare --trace-dir` writes its own save files; this one is the
# hand-made view of the datapath's signals for any trace.
install(FILES sim/vrc_datapath.gtkw sim/vrc_imp_datapath.gtkw sim/vrc_rc_datapath.gtkw DESTINATION ${VRC_INSTALL_DATADIR}/gtkwave)
# `vrc serve` embeds the page (host/serve/CMakeLists.txt) and needs none of
# these; they are installed for a team that hosts or changes the page.
install(DIRECTORY host/serve/web/ DESTINATION ${VRC_INSTALL_DATADIR}/web
        FILES_MATCHING PATTERN "*.html" PATTERN "*.js" PATTERN "*.css")
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The libraries a program links (find_package(vrc), docs in README.md):
#   vrc::board   the Verilated board, the PCI driver and the RTL engine over them
#   vrc::render  the bit-exact software renderer and the datapath contract model
#   vrc::io      the importers, exporters and image files
# The layers below them are exported too, since static libraries carry their
# dependencies; a consumer names only these three.
add_library(vrc_board INTERFACE)
target_link_libraries(vrc_board INTERFACE vrc_engine_rtl vrc_driver vrc_sim)
add_library(vrc_render INTERFACE)
target_link_libraries(vrc_render INTERFACE vrc_engine_software vrc_core)
add_library(vrc::board ALIAS vrc_board)
add_library(vrc::render ALIAS vrc_render)
add_library(vrc::io ALIAS vrc_io)
set(_vrc_exported vrc_board vrc_render vrc_io vrc_core vrc_regmap vrc_driver
    vrc_sim_models vrc_sim vrc_engine_api vrc_engine_software vrc_engine_hardware
    vrc_engine_rtl)
if(TARGET vrc_sim_cov_models)
  list(APPEND _vrc_exported vrc_sim_cov_models)
endif()
foreach(t ${_vrc_exported})
  string(REGEX REPLACE "^vrc_" "" _name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${_name})
endforeach()
install(TARGETS ${_vrc_exported} EXPORT vrcTargets
        ARCHIVE DESTINATION ${VRC_INSTALL_PKGLIBDIR})
install(EXPORT vrcTargets NAMESPACE vrc:: DESTINATION ${VRC_INSTALL_CMAKEDIR})

# Their headers, rooted as in the tree (#include "host/core/volume.h").
foreach(dir host/core host/io host/driver host/engines host/engines/hardware host/engines/rtl)
  file(GLOB _vrc_headers ${PROJECT_SOURCE_DIR}/${dir}/*.h)
  install(FILES ${_vrc_headers} DESTINATION ${VRC_INSTALL_INCLUDEDIR}/${dir})
endforeach()
install(FILES sim/board.h sim/sram.h DESTINATION ${VRC_INSTALL_INCLUDEDIR}/sim)
install(FILES ${PROJECT_BINARY_DIR}/generated/rtl/vrc_pkg.h ${PROJECT_BINARY_DIR}/generated/rtl/vrc_rc_pkg.h
        DESTINATION ${VRC_INSTALL_INCLUDEDIR}/rtl)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vrcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/vrcConfig.cmake INSTALL_DESTINATION ${VRC_INSTALL_CMAKEDIR})
# 0.x: a consumer asking for 0.5 gets any 0.y; asking for 1 or 99 fails at
# configure time with CMake's own message.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vrcConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vrcConfig.cmake
              ${PROJECT_BINARY_DIR}/vrcConfigVersion.cmake
        DESTINATION ${VRC_INSTALL_CMAKEDIR})

# `make package`: a Debian package of all of the above, installed under /usr.
# Its Depends: come from dpkg-shlibdeps on vrc and the module (libopenimageio,
# libpng, zlib, ...); the headers and the CMake package need the -dev
# packages of what vrcConfig.cmake finds.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME vrc)
set(CPACK_PACKAGE_VENDOR "vrc")
set(CPACK_PACKAGE_CONTACT "vrc developers <vrc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "volume ray-caster coprocessor: Verilated RTL, host driver, renderers, the vrc command")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# vrc sheet, histogram -o, map show and the analysis plots run gnuplot; the
# Python module's arrays are numpy's (the command needs neither).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
if(VRC_BUILD_PYTHON)
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "${CPACK_DEBIAN_PACKAGE_RECOMMENDS}, python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "gtkwave, nlohmann-json3-dev, libpng-dev, zlib1g-dev, libbz2-dev, libnifti2-dev")
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/package)
include(CPack)
