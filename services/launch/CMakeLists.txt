add_executable(dg-launch main.cpp supervisor.cpp)
target_include_directories(dg-launch PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-launch PRIVATE dg_dds dg_scenario dg_metrics dg_netem dg_netns dg_util CLI11::CLI11 nlohmann_json::nlohmann_json)
# Everything a mission runs: `cmake --build --target dg-launch` builds a launchable set.
add_dependencies(dg-launch dg-record dg-sim dg-mapper dg-paas dg-guidance dg-agent dg-ctl dg-netem)
