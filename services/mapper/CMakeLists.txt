add_executable(dg-mapper main.cpp mapper_node.cpp)
target_include_directories(dg-mapper PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-mapper PRIVATE dg_dds dg_msgconv dg_params dg_map dg_sim CLI11::CLI11)
