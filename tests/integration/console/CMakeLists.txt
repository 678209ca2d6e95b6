# SPDX-License-Identifier: MIT
# The web console in headless Chromium (Debian chromium, chromium-driver, python3-selenium):
# the pages load without browser errors, a query typed into YASGUI fills the table, a task's
# view goes Running -> Success. Screenshots go to test-artifacts/console in the build tree.
find_program(RKG_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RKG_SYSTEM_PYTHON AND TARGET rkgd)
  add_test(NAME integration.console
           COMMAND ${RKG_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/console_test.py)
  set_tests_properties(integration.console PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;PYTHONPATH=${CMAKE_SOURCE_DIR}/tests/integration/http;RKG_ARTIFACTS_DIR=${CMAKE_BINARY_DIR}/test-artifacts/console"
    SKIP_RETURN_CODE 77 TIMEOUT 1200)
endif()
