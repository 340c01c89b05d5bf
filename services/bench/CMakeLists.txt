add_executable(dg-bench main.cpp bench_minco.cpp bench_paas.cpp bench_map.cpp bench_guidance.cpp bench_missions.cpp)
target_link_libraries(dg-bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json
  dg_traj dg_formation dg_map dg_sim dg_guidance dg_runner spdlog::spdlog)
