add_subdirectory(bench)
add_subdirectory(ctl)
add_subdirectory(skeleton)
