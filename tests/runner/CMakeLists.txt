dg_add_test(test_runner SOURCES test_runner.cpp LIBS dg_runner LABELS runner)
target_compile_definitions(test_runner PRIVATE DG_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  DG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  DG_RUN="$<TARGET_FILE:dg-run>")
add_dependencies(test_runner dg-run)
