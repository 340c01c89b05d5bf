dg_add_test(test_report SOURCES test_report.cpp LIBS dg_report dg_runner dg_util LABELS report)
target_compile_definitions(test_report PRIVATE DG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  DG_REPORT="$<TARGET_FILE:dg-report>" DG_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(test_report dg-report)

# The report as a person gets it: a short real run, its report.html in headless Chromium and its
# run.mcap read back by @mcap/core. One flight (report_fly) serves both.
set(run ${CMAKE_CURRENT_BINARY_DIR}/run)
add_test(NAME report_fly COMMAND ${CMAKE_COMMAND} -DDG_RUN=$<TARGET_FILE:dg-run>
  -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/triangle3-join.yaml -DOUT=${run} -P ${CMAKE_CURRENT_SOURCE_DIR}/fly.cmake)
set_tests_properties(report_fly PROPERTIES FIXTURES_SETUP report_run LABELS report TIMEOUT 120)
set(env NODE_PATH=${DG_NODE_MODULES} DG_REPORT=$<TARGET_FILE:dg-report> DG_RUN_DIR=${run}
  DG_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data DG_TMP=${CMAKE_CURRENT_BINARY_DIR})
foreach(name page mcap)
  add_test(NAME report_${name} COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.test.cjs)
  set_tests_properties(report_${name} PROPERTIES ENVIRONMENT "${env}" FIXTURES_REQUIRED report_run LABELS report
    TIMEOUT 120)
endforeach()
