dg_add_test(test_traj
  SOURCES test_trajectory.cpp test_minco.cpp test_penalty.cpp test_lbfgs.cpp
  LIBS dg_traj LABELS traj)
