dg_add_library(dg_planner
  SOURCES terms.cpp safety.cpp agent_planner.cpp agent.cpp laplacian.cpp replan_queue.cpp agent_host.cpp global_path.cpp swarm_index.cpp
  PUBLIC_LIBS dg_traj dg_map dg_formation Eigen3::Eigen)
