dg_add_library(dg_sim SOURCES world.cpp lidar.cpp PUBLIC_LIBS Eigen3::Eigen PRIVATE_LIBS dg_util)
