# SPDX-License-Identifier: MIT
# Error analysis, the benchmark, histograms and plots. Core, io, engines.
add_library(vrc_analysis STATIC analysis.cc bench.cc bench_angle.cc bench_axis.cc bench_fresh.cc bench_report.cc
            bench_raycast.cc bench_raycast_rtl.cc bench_scenes.cc bench_shade.cc bench_view.cc histogram.cc plot.cc sample_shading.cc)
target_link_libraries(vrc_analysis PUBLIC vrc_core vrc_io vrc_engines)
vrc_warnings(vrc_analysis)
