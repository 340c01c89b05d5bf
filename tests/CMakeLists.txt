add_subdirectory(dds)
add_subdirectory(traj)
add_subdirectory(planner)
