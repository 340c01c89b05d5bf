# PX4's topics on a participant (the bridge's side, the emulated PX4's, a monitor's), shared by dg-px4,
# dg-sim --px4 and the tests; the only Fast DDS user of the px4_msgs types.
add_library(dg_px4_link STATIC link.cpp)
target_include_directories(dg_px4_link PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(dg_px4_link PUBLIC dg_dds dg_px4 PRIVATE dg_px4_msg_pubsub)

add_executable(dg-px4 main.cpp px4_node.cpp)
target_link_libraries(dg-px4 PRIVATE dg_px4_link dg_msgconv dg_params dg_formation CLI11::CLI11)
