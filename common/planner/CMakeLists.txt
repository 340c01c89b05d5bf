dg_add_library(dg_planner
  SOURCES terms.cpp safety.cpp agent_planner.cpp laplacian.cpp
  PUBLIC_LIBS dg_traj Eigen3::Eigen)
