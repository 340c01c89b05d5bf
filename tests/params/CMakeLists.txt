dg_add_test(test_params SOURCES test_params.cpp LIBS dg_params dg_scenario dg_runner LABELS params)
target_compile_definitions(test_params PRIVATE DG_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
