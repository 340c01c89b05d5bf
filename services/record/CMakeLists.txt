add_executable(dg-record main.cpp record_node.cpp)
target_include_directories(dg-record PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-record PRIVATE dg_hear dg_msgconv CLI11::CLI11)
