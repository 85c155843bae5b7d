# SPDX-License-Identifier: MIT
# The static and formal checks of rtl/ (issue 4), quick settings for CTest;
# `make lint` and `make formal` run the same scripts in full. verif_formal
# proves both cores (VRC_FORMAL_CORES; the interleaved one at B = 8 with 2
# slots in the quick run, see scripts/formal.sh).
add_test(NAME verif_lint
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/lint.sh ${CMAKE_CURRENT_BINARY_DIR}/lint)
add_test(NAME verif_formal
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/formal.sh --quick
                 ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(verif_lint verif_formal PROPERTIES LABELS verif TIMEOUT 900)
set_tests_properties(verif_formal PROPERTIES ENVIRONMENT "VRC_FORMAL_CORES=single interleaved")
# The improved core's shading stage (issue 28): S1, S2 proved by ABC for
# every input, S3 by BMC, the instances at B = 8..16 (about 40 s of CPU,
# 2 minutes on a loaded machine; `make formal` also proves S1, S2 with z3).
add_test(NAME verif_formal_shade
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/formal.sh --quick
                 ${CMAKE_CURRENT_BINARY_DIR}/shade)
set_tests_properties(verif_formal_shade PROPERTIES LABELS verif TIMEOUT 600
                     ENVIRONMENT "VRC_FORMAL_CORES=improved")
# The single core only (about a minute of CPU); `make lint` also checks the
# interleaved and improved cores, which their own tests synthesise too.
set_tests_properties(verif_lint PROPERTIES ENVIRONMENT "VRC_LINT_CORES=core")
# P5a must be able to fail: against a reference whose weight drops its
# rounding bit (VRC_REF_WRONG) the proof is refuted at B = 8 and 12 (issue 19);
# so must S1 and S2 against a colour without its rounding bit or its clamp
# and an opacity without its rounding bit (issue 28).
add_test(NAME verif_formal_wrong_ref
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/formal.sh --wrong-ref
                 ${CMAKE_CURRENT_BINARY_DIR}/wrong_ref)
set_tests_properties(verif_formal_wrong_ref PROPERTIES LABELS verif TIMEOUT 900
                     ENVIRONMENT "VRC_FORMAL_WIDTHS=8 12;VRC_FORMAL_BMC=3")
# The ray-casting interpolator (issue 29): R1 the composition (ABC) at 8, 12,
# 16 bits unsigned and 17 signed, R2 the algebra (z3), R3 the lerp at every
# weight with its voxels free at InWidth 9 (ABC BDDs), R4 the lerp modulo
# its width with every input free at each InWidth 9 .. 33 (ABC; with R2 the
# contract's lerp at every width, the 16-bit data's included): about 75 s
# of CPU, nearly 4 minutes on a loaded machine, hence `slow`. `make formal`
# adds R3 at InWidth 13; verif_formal_wrong_ref refutes R1, R3 and R4
# against a wrong rounding and wrong lerps.
add_test(NAME verif_formal_rcinterp
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/formal.sh --quick
                 ${CMAKE_CURRENT_BINARY_DIR}/rcinterp)
set_tests_properties(verif_formal_rcinterp PROPERTIES LABELS "verif;slow" TIMEOUT 900
                     ENVIRONMENT "VRC_FORMAL_CORES=raycast")
