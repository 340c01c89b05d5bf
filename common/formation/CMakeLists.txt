dg_add_library(dg_formation
  SOURCES outline.cpp geometry.cpp shape.cpp lloyd.cpp assignment.cpp paas.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS dg_util spdlog::spdlog)
