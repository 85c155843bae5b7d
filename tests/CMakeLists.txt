# SPDX-License-Identifier: MIT
# GoogleTest suites mirroring the source folders, registered with CTest.
include(GoogleTest)
# The suites include from the tree's top (tests/..., host/..., sim/...).
include_directories(${PROJECT_SOURCE_DIR})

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
    VRC_BIN_DEFAULT="$<TARGET_FILE:vrc>" VRC_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}"
    VRC_DATA_DIR_DEFAULT="${CMAKE_BINARY_DIR}/data")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${T_LABELS}
                                  ENVIRONMENT VRC_BIN=$<TARGET_FILE:vrc>)
endfunction()

# The host's suites, a folder a layer as host/ is (tests/host/).
find_package(BZip2 REQUIRED)
add_subdirectory(host)
# make data's fetch by content hash (cmake/data.cmake) on stores of its own:
# right bytes taken, wrong ones, a missing and an unreadable store refused.
add_test(NAME data_fetch COMMAND bash ${PROJECT_SOURCE_DIR}/tests/data/fetch_test.sh
                                 ${PROJECT_SOURCE_DIR})
set_tests_properties(data_fetch PROPERTIES LABELS unit TIMEOUT 300)
# Plain make and make build install nothing (scripts/install-deps.sh check).
add_test(NAME deps_check COMMAND bash ${PROJECT_SOURCE_DIR}/tests/deps/check_test.sh
                                 ${PROJECT_SOURCE_DIR})
set_tests_properties(deps_check PROPERTIES LABELS unit TIMEOUT 120)
# A short libFuzzer run of every file parser (`make fuzz` runs them longer).
add_test(NAME fuzz_parsers_short COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 10)
set_tests_properties(fuzz_parsers_short PROPERTIES LABELS fuzz TIMEOUT 1200
                     ENVIRONMENT "VRC_FUZZ_DIR=${CMAKE_BINARY_DIR}/fuzz")
# The ray-interleaved core and the FPGA synthesis smoke test (issue 7).
include(${CMAKE_CURRENT_SOURCE_DIR}/rtl/interleaved.cmake)
# The SystemC board, its engine and the bus timing model (issue 6).
include(${CMAKE_CURRENT_SOURCE_DIR}/systemc/systemc.cmake)

# The ray-casting core's SDRAM: chip model, checker and controller (issue 29).
include(${CMAKE_CURRENT_SOURCE_DIR}/raycast/sdram.cmake)
# The RTL blocks, lint and synthesis; the board.
add_subdirectory(rtl)
# The ray-casting core's arithmetic front end (issue 29, docs/RAYCAST.md).
add_subdirectory(raycast)
add_subdirectory(sim)
# The layers of host/ and sim/ (docs/ARCHITECTURE.md): no include crosses a
# forbidden line, and the check catches one planted for every rule.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering_includes
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME layering_includes_catches
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(layering_includes layering_includes_catches PROPERTIES LABELS lint)
# Every source file carries its SPDX licence line, and the check catches one without.
add_test(NAME spdx_lines
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/spdx.py ${PROJECT_SOURCE_DIR})
add_test(NAME spdx_lines_catches
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/spdx.py --self-test
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(spdx_lines spdx_lines_catches PROPERTIES LABELS lint)
# The examples README.md and docs/ show, run as shown with the lines they print
# (docs_examples_data: those on the real volumes, with the data tests).
add_test(NAME docs_examples
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_examples.py
                 --vrc $<TARGET_FILE:vrc> --data "")
add_test(NAME docs_examples_catches
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_examples.py
                 --self-test --vrc $<TARGET_FILE:vrc>)
set_tests_properties(docs_examples docs_examples_catches PROPERTIES LABELS docs TIMEOUT 900)
add_test(NAME docs_examples_data
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_examples.py
                 --vrc $<TARGET_FILE:vrc> --data ${CMAKE_BINARY_DIR}/data --require-data)
set_tests_properties(docs_examples_data PROPERTIES LABELS "data;docs" TIMEOUT 900
                     SKIP_RETURN_CODE 77)
# docs/DATAPATH.md, the contract, against the tests' hand-typed copies of its
# anchors (tests/contract_anchors.h, tests/cross_sim/vrc_anchor_tb.sv) and its
# own rules; no file cites the contract outside the repository. The second
# changes a number in each copy in a scratch tree and checks it is caught.
add_test(NAME contract_doc
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_contract.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME contract_doc_catches
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_contract.py
                 --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(contract_doc contract_doc_catches PROPERTIES LABELS lint)
# The verification flow (issue 4): lint, formal proofs, cross-simulation.
add_subdirectory(formal)
add_subdirectory(cross_sim)
# The installed command, the .deb and a project linking the installed libraries.
add_subdirectory(package)
