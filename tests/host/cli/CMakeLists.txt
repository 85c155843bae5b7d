# SPDX-License-Identifier: MIT
# host/cli: the `vrc` command run as a user would (issue 14: safe saves,
# bounded allocations, checked options).
vrc_test(cli_render_tests SOURCES cli_render_test.cc LIBS vrc_io vrc_engine_software)
vrc_test(cli_map_tests SOURCES cli_map_test.cc LIBS vrc_core PkgConfig::OIIO)
vrc_test(hostile_tests SOURCES hostile_cli_test.cc LIBS vrc_io PkgConfig::OIIO LABELS io)
vrc_test(compare_tests SOURCES compare_test.cc LIBS vrc_core)
# compare, faults, traces and regress on the ray-casting core (issue 29).
vrc_test(compare_rc_tests SOURCES compare_rc_test.cc LIBS vrc_core)
# `vrc --version`, help, suggestions, exit codes (issue 16).
vrc_test(cli_usage_tests SOURCES cli_usage_test.cc ${PROJECT_SOURCE_DIR}/host/cli/suggest.cc)
target_compile_definitions(cli_usage_tests PRIVATE VRC_TEST_VERSION="${PROJECT_VERSION}"
                           VRC_TEST_VERILATOR="${verilator_VERSION}")
# --json's version and schema, "-" for standard output (issue 16).
vrc_test(cli_output_tests SOURCES cli_output_test.cc LIBS vrc_core)
target_compile_definitions(cli_output_tests PRIVATE VRC_TEST_VERSION="${PROJECT_VERSION}")
# `vrc render --view / --basis` (issue 17).
vrc_test(cli_view_tests SOURCES cli_view_test.cc LIBS vrc_io vrc_engine_software)
# `vrc orbit` (issue 17): frames against `vrc render --view`, the MP4.
vrc_test(orbit_tests SOURCES orbit_test.cc LIBS vrc_io)
# Issue 25, findings 1 and 7: saves over devices, pipes and sockets; files
# and names read wrong or silently; options accepted empty or out of range.
vrc_test(hostile_files_tests SOURCES hostile_files_test.cc LIBS vrc_io PkgConfig::OIIO
         LABELS io)
# World-space views, --up, named views (issue 27, docs/DATAPATH.md "World-space views").
vrc_test(cli_world_tests SOURCES cli_world_test.cc LIBS vrc_io vrc_engine_software)
# `vrc import raw`: types, spacing, origin, byte order, headerless files (issue 27).
vrc_test(cli_raw_tests SOURCES cli_raw_test.cc LIBS vrc_core)
vrc_test(cli_raw_data_tests SOURCES cli_raw_data_test.cc LIBS vrc_core LABELS data)
# Every option of every command given malformed values: exit 2, one line (issue 27).
vrc_test(cli_exit_codes_tests SOURCES cli_exit_codes_test.cc LIBS vrc_io)
# Shading, gradient opacity, MIP and --values-out end to end (issue 28).
vrc_test(cli_shade_tests SOURCES cli_shade_test.cc LIBS vrc_io vrc_engine_software)
