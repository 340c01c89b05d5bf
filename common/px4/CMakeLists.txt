# PX4's frames, names, clock, setpoints and offboard rules: the bridge's (dg-px4) and the emulated
# PX4's (dg-sim --px4), on the generated px4_msgs types (fastcdr only), never Fast DDS.
dg_add_library(dg_px4 SOURCES frames.cpp names.cpp clock.cpp setpoint.cpp validate.cpp bridge.cpp autopilot.cpp
  PUBLIC_LIBS dg_px4_msg_types dg_ros2 dg_traj dg_sim Eigen3::Eigen PRIVATE_LIBS dg_limits dg_util)
