dg_add_test(test_px4_frames SOURCES test_frames.cpp LIBS dg_px4 LABELS px4)
dg_add_test(test_px4_offboard SOURCES test_offboard.cpp LIBS dg_px4 dg_params LABELS px4)

# The wire test: Cyclone DDS reads dg-px4's and the emulated PX4's topics with types its own idlc
# makes from the same IDL. Required as tests/ros2 requires it: without it the test would prove nothing.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(FATAL_ERROR "Cyclone DDS not found: the PX4 wire test (tests/px4) needs cyclonedds-dev and "
                      "cyclonedds-tools, which deploy/dg setup installs")
endif()
enable_language(C)  # idlc writes C
idlc_generate(TARGET dg_px4_cyclone_types FILES ${DG_PX4_IDL} BASE_DIR ${PROJECT_SOURCE_DIR}/idl/px4
  INCLUDES ${PROJECT_SOURCE_DIR}/idl/px4 NO_TYPE_INFO DEFAULT_EXTENSIBILITY final FEATURES case-sensitive)
add_executable(cyclone-px4-echo cyclone_px4_echo.cpp)
target_link_libraries(cyclone-px4-echo PRIVATE dg_px4_cyclone_types CycloneDDS::ddsc)
target_include_directories(cyclone-px4-echo PRIVATE ${PROJECT_SOURCE_DIR}/tests)

dg_add_test(test_px4_wire SOURCES test_wire.cpp LIBS dg_px4_link dg_msgconv dg_formation LABELS px4)
target_compile_definitions(test_px4_wire PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_SCENARIOS="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  DG_CYCLONE_CONFIG="${PROJECT_SOURCE_DIR}/tests/ros2/cyclone-loopback.xml")
add_dependencies(test_px4_wire dg-px4 dg-sim cyclone-px4-echo)

# One mission at a time, as tests/services' launches: stale shared memory is not told apart.
dg_add_test(test_px4_mission SOURCES test_mission.cpp LIBS dg_util nlohmann_json::nlohmann_json LABELS px4
  LOCK dds_shm)
target_compile_definitions(test_px4_mission PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_SCENARIOS="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(test_px4_mission dg-launch dg-px4 dg-sim)
