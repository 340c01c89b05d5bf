add_subdirectory(dds)
add_subdirectory(traj)
add_subdirectory(formation)
add_subdirectory(planner)
