dg_add_test(test_sim_mapper SOURCES test_sim_mapper.cpp LIBS dg_dds dg_msgconv dg_map dg_params dg_sim LABELS map)
target_compile_definitions(test_sim_mapper PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_sim_mapper dg-sim dg-mapper)

dg_add_test(test_guidance_service SOURCES test_guidance_service.cpp LIBS dg_dds dg_msgconv LABELS guidance)
target_compile_definitions(test_guidance_service PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_guidance_service dg-guidance)

# One mission at a time: a killed service's shared memory is stale until its dg-launch cleans up,
# and the shared-memory checks cannot tell whose it is.
dg_add_test(test_launch SOURCES test_launch.cpp LIBS dg_dds dg_msgconv dg_metrics dg_scenario dg_util
  nlohmann_json::nlohmann_json LABELS launch LOCK dds_shm)
target_compile_definitions(test_launch PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_SCENARIOS="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(test_launch dg-launch)

dg_add_test(test_agent_service SOURCES test_agent_service.cpp LIBS dg_dds dg_msgconv dg_guidance LABELS planner)
target_compile_definitions(test_agent_service PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_agent_service dg-agent)

dg_add_test(test_launch_faults SOURCES test_launch_faults.cpp LIBS dg_dds dg_formation dg_util nlohmann_json::nlohmann_json
  LABELS faults LOCK dds_shm)
target_compile_definitions(test_launch_faults PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_SCENARIOS="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(test_launch_faults dg-launch)
