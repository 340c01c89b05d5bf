add_executable(dg-paas main.cpp paas_node.cpp)
target_include_directories(dg-paas PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-paas PRIVATE dg_dds dg_msgconv dg_params CLI11::CLI11)
