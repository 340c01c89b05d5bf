add_subdirectory(util)
add_subdirectory(msgs)
add_subdirectory(dds)
add_subdirectory(traj)
