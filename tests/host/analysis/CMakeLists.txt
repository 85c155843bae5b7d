# SPDX-License-Identifier: MIT
# host/analysis: error analysis and numerical stress (issue 5), bench's batch
# timing, histograms and plots; skipping on the real volumes with bench's maps.
vrc_test(analysis_tests SOURCES analysis_test.cc numerics_test.cc bench_test.cc
         LIBS vrc_analysis LABELS perf)
vrc_test(map_tests SOURCES histogram_test.cc plot_test.cc LIBS vrc_analysis PkgConfig::OIIO)
vrc_test(perf_data_tests SOURCES skip_data_test.cc LIBS vrc_analysis LABELS data)
# docs/NUMERICS.md "12 bits at an angle": the verdict's direction on the
# sphere and the walnut at 30,0 and 45,45.
vrc_test(view_numerics_data_tests SOURCES view_numerics_data_test.cc LIBS vrc_analysis
         LABELS data)
# A ray's samples with their shading (issue 28): what vrc compare reports.
vrc_test(sample_shading_tests SOURCES sample_shading_test.cc LIBS vrc_analysis)
