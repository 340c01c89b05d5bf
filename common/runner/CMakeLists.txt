dg_add_library(dg_runner
  SOURCES mission.cpp meter.cpp recording.cpp intake.cpp
  PUBLIC_LIBS dg_params dg_scenario dg_metrics dg_planner dg_guidance dg_map dg_sim dg_formation nlohmann_json::nlohmann_json
  PRIVATE_LIBS spdlog::spdlog)
