# The renderer interface (vrc_engine_api), the engines that implement it, and
# vrc_engines, which links them all for the layers above.
add_library(vrc_engine_api STATIC renderer.cc)
target_link_libraries(vrc_engine_api PUBLIC vrc_core)
vrc_warnings(vrc_engine_api)

add_subdirectory(software)
add_subdirectory(rtl)
add_subdirectory(systemc)

add_library(vrc_engines INTERFACE)
target_link_libraries(vrc_engines INTERFACE vrc_engine_api vrc_engine_software
                      vrc_engine_rtl vrc_engine_systemc)
