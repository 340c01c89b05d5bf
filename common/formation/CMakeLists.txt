dg_add_library(dg_formation
  SOURCES outline.cpp geometry.cpp shape.cpp lloyd.cpp assignment.cpp paas.cpp paas_host.cpp dvs.cpp
  PUBLIC_LIBS dg_traj Eigen3::Eigen
  PRIVATE_LIBS dg_limits dg_util spdlog::spdlog)
