dg_add_test(test_ros2_names SOURCES test_names.cpp LIBS dg_ros2 dg_ros2_msg_pubsub LABELS ros2)
dg_add_test(test_ros2_convert SOURCES test_convert.cpp LIBS dg_ros2 LABELS ros2)
