dg_add_test(test_sim_mapper SOURCES test_sim_mapper.cpp LIBS dg_dds dg_msgconv dg_map dg_sim LABELS map)
target_compile_definitions(test_sim_mapper PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_sim_mapper dg-sim dg-mapper)

dg_add_test(test_guidance_service SOURCES test_guidance_service.cpp LIBS dg_dds dg_msgconv LABELS guidance)
target_compile_definitions(test_guidance_service PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_guidance_service dg-guidance)

dg_add_test(test_mission SOURCES test_mission.cpp LIBS dg_dds dg_msgconv dg_metrics dg_scenario
  nlohmann_json::nlohmann_json LABELS mission)
target_compile_definitions(test_mission PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_SCENARIOS="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(test_mission dg-sim dg-mapper dg-paas dg-guidance dg-agent dg-ctl dg-record)
