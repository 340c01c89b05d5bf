add_executable(dg-sim main.cpp sim_node.cpp)
target_include_directories(dg-sim PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-sim PRIVATE dg_dds dg_msgconv dg_params dg_sim dg_px4_link CLI11::CLI11)
