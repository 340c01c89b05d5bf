# The gap benchmark's trials and aggregation, shared by `dg-bench gap` and its ctest (tests/bench).
dg_add_library(dg_gapbench SOURCES gap.cpp PUBLIC_LIBS dg_runner dg_scenario)
target_include_directories(dg_gapbench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(dg-bench main.cpp bench_minco.cpp bench_paas.cpp bench_map.cpp bench_guidance.cpp bench_missions.cpp bench_gap.cpp
  bench_laplacian.cpp bench_soak.cpp bench_disturbance.cpp bench_scale.cpp)
target_link_libraries(dg-bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json
  dg_traj dg_formation dg_map dg_sim dg_planner dg_guidance dg_runner dg_gapbench dg_launch_plan spdlog::spdlog)
add_dependencies(dg-bench dg-launch)  # dg-bench soak runs it
