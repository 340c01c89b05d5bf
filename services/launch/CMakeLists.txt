# The plan (what to start, in which order, with which arguments) starts nothing, so its tests need
# no DDS, no namespaces and no other binary.
dg_add_library(dg_launch_plan SOURCES plan.cpp PUBLIC_LIBS dg_scenario dg_security PRIVATE_LIBS dg_netem spdlog::spdlog nlohmann_json::nlohmann_json)
target_include_directories(dg_launch_plan PUBLIC ${PROJECT_SOURCE_DIR}/services)
add_executable(dg-launch main.cpp run.cpp supervisor.cpp)
target_include_directories(dg-launch PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg-launch PRIVATE dg_launch_plan dg_dds dg_scenario dg_metrics dg_netem dg_netns dg_util CLI11::CLI11 nlohmann_json::nlohmann_json)
# Everything a mission runs: `cmake --build --target dg-launch` builds a launchable set.
add_dependencies(dg-launch dg-record dg-sim dg-mapper dg-paas dg-guidance dg-agent dg-ctl dg-netem dg-keys)
