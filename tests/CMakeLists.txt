# GoogleTest suites mirroring the source folders, registered with CTest.
include(GoogleTest)

# vrc_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
function(vrc_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  vrc_warnings(${name})
  add_dependencies(${name} vrc)
  # Where the tests find the command and the sources, baked in so that no
  # list-valued CTest property has to carry them (VRC_BIN still overrides).
  target_compile_definitions(${name} PRIVATE
    VRC_BIN_DEFAULT="$<TARGET_FILE:vrc>" VRC_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${T_LABELS}
                                  ENVIRONMENT VRC_BIN=$<TARGET_FILE:vrc>)
endfunction()

vrc_test(host_tests
  SOURCES host/core/datapath_test.cc host/core/volume_test.cc host/core/geometry_test.cc
          host/engines/software/software_renderer_test.cc
  LIBS vrc_analysis)
vrc_test(cli_render_tests SOURCES host/cli/cli_render_test.cc LIBS vrc_analysis)
vrc_test(map_tests
  SOURCES host/core/map_table_test.cc host/analysis/histogram_test.cc host/analysis/plot_test.cc
  LIBS vrc_analysis PkgConfig::OIIO)
vrc_test(cli_map_tests SOURCES host/cli/cli_map_test.cc LIBS vrc_analysis PkgConfig::OIIO)
# Image files: PNG by libpng, the OpenImageIO module (issue 5).
vrc_test(image_tests SOURCES host/io/image_test.cc LIBS vrc_analysis PkgConfig::OIIO)
# Generated volumes, importers and their hostile inputs (issues 2, 3).
vrc_test(io_tests SOURCES host/io/generate_test.cc host/io/import_test.cc
         LIBS vrc_analysis PkgConfig::OIIO
         LABELS io)  # a label: with none, gtest_discover_tests drops ENVIRONMENT
# Issue 14: safe saves, bounded allocations, checked options (the command).
vrc_test(hostile_tests SOURCES host/cli/hostile_cli_test.cc LIBS vrc_analysis PkgConfig::OIIO
         LABELS io)
vrc_test(io_data_tests SOURCES host/io/import_data_test.cc LIBS vrc_analysis LABELS data)
# Real scans, first try (issue 15): fitted maps, any file, orientation, export.
find_package(BZip2 REQUIRED)
vrc_test(real_scans_tests SOURCES host/io/real_scans_test.cc host/io/nrrd_variants_test.cc
         LIBS vrc_analysis BZip2::BZip2 ZLIB::ZLIB PkgConfig::OIIO LABELS io)
vrc_test(real_scans_data_tests SOURCES host/io/real_scans_data_test.cc LIBS vrc_analysis
         LABELS data)
# A short libFuzzer run of every file parser (`make fuzz` runs them longer).
add_test(NAME fuzz_parsers_short COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 10)
set_tests_properties(fuzz_parsers_short PROPERTIES LABELS fuzz TIMEOUT 1200
                     ENVIRONMENT "VRC_FUZZ_DIR=${CMAKE_BINARY_DIR}/fuzz")
# Skipping, error analysis and numerical stress (issue 5).
vrc_test(perf_tests
  SOURCES host/core/empty_space_test.cc host/engines/software/skip_test.cc host/analysis/numerics_test.cc
          host/analysis/analysis_test.cc
  LIBS vrc_analysis LABELS perf)
# The same skip checks through the scalar engine (machines without AVX2).
add_test(NAME perf_tests_scalar_engine COMMAND perf_tests --gtest_filter=Skipping.*)
set_tests_properties(perf_tests_scalar_engine PROPERTIES ENVIRONMENT "VRC_SOFTWARE_SCALAR=1")
# The software engine's shared thread pool and bench's batch timing; the
# engine's checks again through its AVX2 and scalar paths (machines without
# AVX-512 or AVX2).
vrc_test(thread_pool_tests SOURCES host/core/thread_pool_test.cc LIBS vrc_analysis)
# Any view direction's geometry and resampling (DATAPATH.md), core alone.
vrc_test(view_tests SOURCES host/core/view_test.cc LIBS vrc_core)
foreach(isa avx2 scalar)
  add_test(NAME SoftwareRenderer_${isa}_engine
           COMMAND host_tests --gtest_filter=SoftwareRenderer.*)
  add_test(NAME Skipping_${isa}_engine COMMAND perf_tests --gtest_filter=Skipping.*)
  set_tests_properties(SoftwareRenderer_${isa}_engine Skipping_${isa}_engine
                       PROPERTIES ENVIRONMENT "VRC_SOFTWARE_ISA=${isa}" LABELS unit)
endforeach()
# The contract's anchors through the software engine under each ISA it has,
# and which ISA actually ran (issue 19); one process an ISA (it is chosen once).
vrc_test(software_anchor_tests SOURCES host/engines/software/software_anchor_test.cc LIBS vrc_analysis)
foreach(isa scalar avx2 avx512)
  add_test(NAME SoftwareAnchors_${isa}_engine COMMAND software_anchor_tests)
  set_tests_properties(SoftwareAnchors_${isa}_engine
                       PROPERTIES ENVIRONMENT "VRC_SOFTWARE_ISA=${isa}" LABELS unit)
endforeach()
vrc_test(perf_data_tests SOURCES host/engines/software/skip_data_test.cc LIBS vrc_analysis LABELS data)
# The ray-interleaved core and the FPGA synthesis smoke test (issue 7).
include(${CMAKE_CURRENT_SOURCE_DIR}/rtl/interleaved.cmake)
# `vrc serve` (issue 8): its JSON API, and the page in headless Chromium.
vrc_test(web_tests SOURCES host/serve/server_test.cc LIBS vrc_serve)
# Issue 14: the Host check, tokens, slow and chunked clients.
vrc_test(web_guard_tests SOURCES host/serve/http_guard_test.cc LIBS vrc_serve)
add_test(NAME web_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/host/serve/run_browser_test.sh
                 $<TARGET_FILE:vrc> ${CMAKE_CURRENT_BINARY_DIR}/web_browser)
set_tests_properties(web_browser PROPERTIES LABELS browser TIMEOUT 600)
# The SystemC board, its engine and the bus timing model (issue 6).
include(${CMAKE_CURRENT_SOURCE_DIR}/systemc/systemc.cmake)

# The RTL blocks, lint and synthesis; the board; the RTL engine.
add_subdirectory(rtl)
add_subdirectory(sim)
vrc_test(rtl_engine_tests SOURCES host/engines/rtl/rtl_engine_test.cc LIBS vrc_analysis)
vrc_test(compare_tests SOURCES host/cli/compare_test.cc LIBS vrc_analysis)
vrc_test(rtl_il_engine_tests SOURCES host/engines/rtl/rtl_il_engine_test.cc LIBS vrc_analysis)
# The verification flow (issue 4): lint, formal proofs, cross-simulation.
add_subdirectory(formal)
add_subdirectory(cross_sim)
