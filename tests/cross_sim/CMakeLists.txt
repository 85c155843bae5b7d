# Cross-simulation under Icarus Verilog (issue 4): the contract model writes
# the vectors, scripts/cross_sim.sh replays them; `make cross-sim` runs every
# width, CTest a quick seeded run of B = 8, 12, 16, of both cores (the
# interleaved one with gen_vectors --slots 16).
# Only the header-only contract model and the atomic save: no link against
# vrc_host, whose RTL engine would pull every Verilated model into the build.
add_executable(gen_vectors gen_vectors.cc ${PROJECT_SOURCE_DIR}/host/core/atomic_file.cc)
vrc_warnings(gen_vectors)
add_test(NAME verif_cross_sim
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/cross_sim.sh --quick
                 $<TARGET_FILE:gen_vectors> ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(verif_cross_sim PROPERTIES LABELS verif TIMEOUT 600)
# Line/toggle coverage of rtl/ with its functional cover points (fails below
# 95 % line coverage or on a cover point never hit), for each core (the
# interleaved one into coverage/il/); `make coverage` is the same script.
add_test(NAME verif_coverage
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/coverage.sh ${CMAKE_BINARY_DIR})
set_tests_properties(verif_coverage PROPERTIES LABELS verif TIMEOUT 900)
# Mutation testing (issue 19): `make mutate` applies every mutant of
# scripts/mutate.py; CTest runs one end to end (a scratch copy of the tree,
# the mutation, the anchor testbench that kills it, the report), so the
# machinery is known to work. It fails if the mutant survives or its pattern
# no longer matches.
add_test(NAME verif_mutate_one
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/mutate.py
                 --only opacity_round_dropped,model_half_doubled
                 --out ${CMAKE_CURRENT_BINARY_DIR}/mutate_one --gen $<TARGET_FILE:gen_vectors>)
set_tests_properties(verif_mutate_one PROPERTIES LABELS verif TIMEOUT 300)
