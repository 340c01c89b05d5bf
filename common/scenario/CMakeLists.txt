dg_add_library(dg_scenario SOURCES scenario.cpp PUBLIC_LIBS dg_params dg_util dg_sim dg_formation Eigen3::Eigen
  PRIVATE_LIBS dg_limits dg_map)
