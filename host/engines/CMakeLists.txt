# SPDX-License-Identifier: MIT
# The renderer interface (vrc_engine_api), the engines that implement it, and
# vrc_engines, which links them all for the layers above.
add_library(vrc_engine_api STATIC renderer.cc engine_options.cc)
target_link_libraries(vrc_engine_api PUBLIC vrc_core)
vrc_warnings(vrc_engine_api)

add_subdirectory(software)
add_subdirectory(hardware)
add_subdirectory(rtl)
add_subdirectory(systemc)

# The one engine registry: a request (engine, quality, bits, ...) becomes a
# renderer and its statistics JSON here, for every layer above.
add_library(vrc_engines STATIC registry.cc)
target_link_libraries(vrc_engines PUBLIC vrc_engine_api vrc_engine_software
                      vrc_engine_rtl vrc_engine_systemc)
vrc_warnings(vrc_engines)
