add_subdirectory(ctl)
add_subdirectory(skeleton)
