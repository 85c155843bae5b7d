# SPDX-License-Identifier: MIT
# host/engines/rtl: the RTL engines over the Verilated boards of sim/ (the
# interleaved one's test drives the board directly too); the software
# engine is the reference they are checked against.
vrc_test(rtl_engine_tests SOURCES rtl_engine_test.cc LIBS vrc_engine_rtl vrc_engine_software vrc_io)
vrc_test(rtl_il_engine_tests SOURCES rtl_il_engine_test.cc LIBS vrc_engine_rtl vrc_engine_software vrc_sim vrc_io)
# The one hardware render loop under both cores (issue 13).
vrc_test(rtl_render_loop_tests SOURCES render_loop_test.cc LIBS vrc_engine_rtl vrc_engine_hardware vrc_io)
# Any view direction on both cores (issue 17): the host resamples, the
# board composites the samples as voxels.
vrc_test(rtl_view_tests SOURCES view_rtl_test.cc LIBS vrc_engine_rtl vrc_engine_software vrc_io)
# MIP / MinIP on both cores and shading refused (issue 28).
vrc_test(rtl_mip_tests SOURCES mip_rtl_test.cc LIBS vrc_engine_rtl vrc_engine_software vrc_io)
# The improved core on the rtl engine (issue 28): shading, the modes and
# faults in the stage, against the software engine.
vrc_test(rtl_imp_tests SOURCES imp_rtl_test.cc LIBS vrc_engine_rtl vrc_engine_software vrc_io)
# The ray-casting core (issue 29): whole frames on the board, against the
# software engine; the board's protocol errors (drives sim/board_rc.h too).
vrc_test(rtl_rc_tests SOURCES rc_rtl_test.cc rc_leap_test.cc LIBS vrc_engine_rtl vrc_engine_software vrc_sim vrc_io)
# The ray-casting core shading and in MIP / MinIP (issue 29): the gradient on
# the board, the shading stage and its tables, against the software engine.
vrc_test(rtl_rc_shade_tests SOURCES rc_shade_test.cc LIBS vrc_engine_rtl vrc_engine_software vrc_sim vrc_io)
