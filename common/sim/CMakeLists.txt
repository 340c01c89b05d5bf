dg_add_library(dg_sim SOURCES world.cpp lidar.cpp gauss_markov.cpp vehicle.cpp disturbance.cpp cut_off.cpp
  PUBLIC_LIBS Eigen3::Eigen dg_traj dg_safety dg_util PRIVATE_LIBS dg_limits)
