# The software renderers (scalar, AVX2, AVX-512). Core and the interface only.
add_library(vrc_engine_software STATIC software_renderer.cc)
target_link_libraries(vrc_engine_software PUBLIC vrc_engine_api)
vrc_warnings(vrc_engine_software)
