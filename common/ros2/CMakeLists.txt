# ROS 2's wire names and the conversions to ROS 2 messages (dg-ros2). The generated ROS 2 types only
# (fastcdr), never Fast DDS.
dg_add_library(dg_ros2 SOURCES names.cpp convert.cpp
  PUBLIC_LIBS dg_ros2_msg_types dg_msg_types dg_traj dg_formation PRIVATE_LIBS dg_util)
