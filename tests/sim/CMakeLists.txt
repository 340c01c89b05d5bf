dg_add_test(test_sim SOURCES test_world.cpp test_lidar.cpp test_vehicle.cpp test_disturbance.cpp test_cut_off.cpp LIBS dg_sim dg_params dg_util LABELS sim)
