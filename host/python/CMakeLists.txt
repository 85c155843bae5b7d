# SPDX-License-Identifier: MIT
# The Python module `vrc`, beside cli/ at the top: volumes as numpy arrays,
# map tables, renders by any engine of the registry and the error analysis,
# through the same calls as the `vrc` command. Built as
# build/host/python/vrc.cpython-*.so (PYTHONPATH=build/host/python).
# NO_EXTRAS: no link-time optimisation of its own (the libraries' fat LTO
# objects link as plain code) and no strip.
pybind11_add_module(vrc_python MODULE NO_EXTRAS module.cc volume_py.cc map_py.cc render_py.cc
                    shade_py.cc)
set_target_properties(vrc_python PROPERTIES OUTPUT_NAME vrc
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/host/python)
target_link_libraries(vrc_python PRIVATE vrc_analysis vrc_engines vrc_io vrc_core)
# The static libraries' symbols stay inside the module (exports.map): another
# extension with its own nlohmann_json or Verilated runtime never binds to these.
target_link_options(vrc_python PRIVATE
                    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
set_property(TARGET vrc_python APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
if(VRC_HAVE_OIIO)
  add_dependencies(vrc_python vrc_image_oiio)
endif()
# Where the OpenImageIO module is from the installed Python module
# (image_io.cc looks relative to the running executable, here python3).
file(RELATIVE_PATH _vrc_py_module_reldir ${CMAKE_INSTALL_PREFIX}/${VRC_INSTALL_PYTHONDIR}
     ${CMAKE_INSTALL_PREFIX}/${VRC_INSTALL_PKGLIBDIR})
target_compile_definitions(vrc_python PRIVATE
                           VRC_PY_IMAGE_MODULE_RELDIR="${_vrc_py_module_reldir}"
                           VRC_PY_VERSION="${PROJECT_VERSION}")
vrc_warnings(vrc_python)
