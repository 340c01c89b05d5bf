dg_add_library(dg_metrics SOURCES metrics.cpp delivery.cpp PUBLIC_LIBS dg_sim Eigen3::Eigen nlohmann_json::nlohmann_json)
