dg_add_test(test_planner
  SOURCES test_terms.cpp test_safety.cpp test_agent_planner.cpp test_laplacian.cpp test_replan_queue.cpp test_agent.cpp test_agent_host.cpp test_swarm_index.cpp
          test_global_path.cpp
  LIBS dg_planner dg_params dg_sim dg_util LABELS planner)
