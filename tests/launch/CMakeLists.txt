dg_add_test(test_plan SOURCES test_plan.cpp LIBS dg_launch_plan dg_scenario LABELS launch)
target_compile_definitions(test_plan PRIVATE DG_SCENARIOS="${PROJECT_SOURCE_DIR}/deploy/scenarios")
