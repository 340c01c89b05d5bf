add_executable(dg-ros2 main.cpp ros2_node.cpp)
target_include_directories(dg-ros2 PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-ros2 PRIVATE dg_dds dg_msgconv dg_map dg_ros2 dg_ros2_msg_pubsub CLI11::CLI11)
