add_executable(dg-keys main.cpp keys.cpp)
target_include_directories(dg-keys PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-keys PRIVATE dg_security dg_util CLI11::CLI11)
