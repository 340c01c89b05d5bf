dg_add_library(dg_traj
  SOURCES trajectory.cpp minco.cpp penalty.cpp objective.cpp lbfgs.cpp
  PUBLIC_LIBS Eigen3::Eigen)
