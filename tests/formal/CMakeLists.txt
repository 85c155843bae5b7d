# The static and formal checks of rtl/ (issue 4), quick settings for CTest;
# `make lint` and `make formal` run the same scripts in full.
add_test(NAME verif_lint
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/lint.sh ${CMAKE_CURRENT_BINARY_DIR}/lint)
add_test(NAME verif_formal
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/formal.sh --quick
                 ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(verif_lint verif_formal PROPERTIES LABELS verif TIMEOUT 900)
