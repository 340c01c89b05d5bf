add_executable(dg-ctl main.cpp echo.cpp)
target_include_directories(dg-ctl PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-ctl PRIVATE dg_dds dg_msgconv dg_scenario CLI11::CLI11)
