dg_add_library(dg_guidance
  SOURCES dvs.cpp environment.cpp optimizer.cpp search.cpp guidance.cpp
  PUBLIC_LIBS dg_traj dg_formation dg_map dg_sim Eigen3::Eigen
  PRIVATE_LIBS dg_util spdlog::spdlog)
