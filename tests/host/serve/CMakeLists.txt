# SPDX-License-Identifier: MIT
# host/serve: `vrc serve` (issue 8), its JSON API; the Host check, tokens,
# slow and chunked clients (issue 14); the page in headless Chromium.
vrc_test(web_tests SOURCES server_test.cc server_shading_test.cc LIBS vrc_serve)
# Issue 25: files a header names, clients that do not read, the jobs' owners and memory.
vrc_test(web_limit_tests SOURCES server_limits_test.cc LIBS vrc_serve)
vrc_test(web_guard_tests SOURCES http_guard_test.cc LIBS vrc_serve)
# The same engine request at vrc render, vrc compare and the viewer (issue 13).
vrc_test(engine_request_tests SOURCES engine_requests_test.cc LIBS vrc_serve)
add_test(NAME web_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh
                 $<TARGET_FILE:vrc> ${CMAKE_CURRENT_BINARY_DIR}/web_browser)
set_tests_properties(web_browser PROPERTIES LABELS browser TIMEOUT 600)
