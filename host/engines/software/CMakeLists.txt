# SPDX-License-Identifier: MIT
# The software renderers (scalar, AVX2, AVX-512, maximum). Core and the interface only.
# Each vector path is compiled for its instruction set by function attributes
# (software_internal.h), not per-file flags: one binary picks at run time.
add_library(vrc_engine_software STATIC software_renderer.cc software_scalar.cc software_shade.cc
            software_avx2.cc software_avx512.cc software_maximum.cc
            software_view.cc software_view_avx2.cc
            software_view_avx512.cc software_view_bricks.cc software_view_cells.cc
            software_shaded.cc)
target_link_libraries(vrc_engine_software PUBLIC vrc_engine_api)
vrc_warnings(vrc_engine_software)
