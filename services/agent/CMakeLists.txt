add_executable(dg-agent main.cpp agent_node.cpp)
target_include_directories(dg-agent PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-agent PRIVATE dg_dds dg_msgconv dg_params dg_planner dg_map CLI11::CLI11)
