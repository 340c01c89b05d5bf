add_subdirectory(dds)
add_subdirectory(traj)
