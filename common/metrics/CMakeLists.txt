dg_add_library(dg_metrics SOURCES metrics.cpp PUBLIC_LIBS dg_sim dg_util Eigen3::Eigen nlohmann_json::nlohmann_json)
