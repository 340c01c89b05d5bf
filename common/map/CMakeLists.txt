# PCL and OctoMap stay private and out of every public header: only cloud_filter.cpp includes PCL,
# only mapper.cpp and occupancy_map.cpp include OctoMap.
find_package(PCL 1.13 REQUIRED COMPONENTS common filters)
find_package(octomap REQUIRED)
dg_add_library(dg_map
  SOURCES cloud.cpp distance_field.cpp local_map.cpp cloud_filter.cpp mapper.cpp occupancy_map.cpp path_search.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS dg_limits pcl_common pcl_filters octomap spdlog::spdlog)
