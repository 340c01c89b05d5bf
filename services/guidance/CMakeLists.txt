add_executable(dg-guidance main.cpp guidance_node.cpp)
target_include_directories(dg-guidance PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-guidance PRIVATE dg_dds dg_msgconv dg_params dg_guidance CLI11::CLI11)
