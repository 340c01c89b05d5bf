dg_add_test(test_scenario SOURCES test_scenario.cpp LIBS dg_scenario dg_util LABELS scenario)
target_compile_definitions(test_scenario PRIVATE DG_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
