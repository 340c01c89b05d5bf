add_executable(dg-viz main.cpp viz_node.cpp)
target_include_directories(dg-viz PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-viz PRIVATE dg_hear dg_msgconv dg_viz CLI11::CLI11)
