dg_add_test(test_ros2_names SOURCES test_names.cpp LIBS dg_ros2 dg_ros2_msg_pubsub LABELS ros2)
dg_add_test(test_ros2_convert SOURCES test_convert.cpp LIBS dg_ros2 LABELS ros2)

# The wire test: Cyclone DDS, another vendor, reads dg-ros2's mirrors with types that its own idlc
# generates from the same IDL files. Required: without it the test would prove nothing.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(FATAL_ERROR "Cyclone DDS not found: the ROS 2 wire test (tests/ros2) needs cyclonedds-dev and "
                      "cyclonedds-tools, which deploy/dg setup installs")
endif()
enable_language(C)  # idlc writes C
# No type information: like Fast DDS without -typeobject, types match by name alone. Case-sensitive,
# as fastddsgen -cs: else PointField's constant INT8 reads as the keyword int8.
idlc_generate(TARGET dg_ros2_cyclone_types FILES ${DG_ROS2_IDL} BASE_DIR ${PROJECT_SOURCE_DIR}/idl/ros2
  INCLUDES ${PROJECT_SOURCE_DIR}/idl/ros2 NO_TYPE_INFO DEFAULT_EXTENSIBILITY final FEATURES case-sensitive)
add_executable(cyclone-echo cyclone_echo.cpp)
target_link_libraries(cyclone-echo PRIVATE dg_ros2_cyclone_types CycloneDDS::ddsc)
target_include_directories(cyclone-echo PRIVATE ${PROJECT_SOURCE_DIR}/tests)

dg_add_test(test_ros2_wire SOURCES test_wire.cpp LIBS dg_dds dg_msgconv dg_map LABELS ros2)
target_compile_definitions(test_ros2_wire PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclone-loopback.xml")
add_dependencies(test_ros2_wire dg-ros2 cyclone-echo)
