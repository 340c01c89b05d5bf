dg_add_test(test_px4_frames SOURCES test_frames.cpp LIBS dg_px4 LABELS px4)
dg_add_test(test_px4_offboard SOURCES test_offboard.cpp LIBS dg_px4 dg_params LABELS px4)
