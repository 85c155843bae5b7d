# SPDX-License-Identifier: MIT
# host/engines/software: the fixed-point and "maximum" engines, exact
# skipping, the contract's anchors under each instruction set (issue 19).
vrc_test(software_tests SOURCES software_renderer_test.cc skip_test.cc view_render_test.cc
         axis_view_test.cc view_cells_test.cc view_trim_test.cc
         LIBS vrc_engine_software)
# The engine's checks again through its AVX2 and scalar paths (machines
# without AVX-512 or AVX2).
add_test(NAME perf_tests_scalar_engine COMMAND software_tests --gtest_filter=Skipping.*)
set_tests_properties(perf_tests_scalar_engine PROPERTIES ENVIRONMENT "VRC_SOFTWARE_SCALAR=1")
foreach(isa avx2 scalar)
  add_test(NAME SoftwareRenderer_${isa}_engine
           COMMAND software_tests --gtest_filter=SoftwareRenderer.*)
  add_test(NAME Skipping_${isa}_engine COMMAND software_tests --gtest_filter=Skipping.*)
  add_test(NAME ViewRender_${isa}_engine COMMAND software_tests --gtest_filter=ViewRender.*)
  set_tests_properties(SoftwareRenderer_${isa}_engine Skipping_${isa}_engine ViewRender_${isa}_engine
                       PROPERTIES ENVIRONMENT "VRC_SOFTWARE_ISA=${isa}" LABELS unit)
endforeach()
# One process an ISA (it is chosen once), and which ISA actually ran.
vrc_test(software_anchor_tests SOURCES software_anchor_test.cc LIBS vrc_engine_software)
foreach(isa scalar avx2 avx512)
  add_test(NAME SoftwareAnchors_${isa}_engine COMMAND software_anchor_tests)
  set_tests_properties(SoftwareAnchors_${isa}_engine
                       PROPERTIES ENVIRONMENT "VRC_SOFTWARE_ISA=${isa}" LABELS unit)
endforeach()
# Shading, gradient opacity and MIP / MinIP (docs/DATAPATH.md "Shading",
# issue 28) against a brute-force contract, under each instruction set.
vrc_test(shade_render_tests SOURCES shade_render_test.cc LIBS vrc_engine_software vrc_io)
foreach(isa scalar avx2 avx512)
  add_test(NAME shade_render_${isa}_engine COMMAND shade_render_tests)
  set_tests_properties(shade_render_${isa}_engine
                       PROPERTIES ENVIRONMENT "VRC_SOFTWARE_ISA=${isa}" LABELS unit)
endforeach()
# The vector paths of shading and the MIP modes (issue 28), one process an
# ISA, each against the contract read literally.
vrc_test(shade_simd_tests SOURCES shade_simd_test.cc LIBS vrc_engine_software)
foreach(isa scalar avx2 avx512)
  add_test(NAME ShadeSimd_${isa}_engine COMMAND shade_simd_tests)
  set_tests_properties(ShadeSimd_${isa}_engine
                       PROPERTIES ENVIRONMENT "VRC_SOFTWARE_ISA=${isa}" LABELS unit)
endforeach()
