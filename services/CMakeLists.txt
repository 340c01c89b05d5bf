add_subdirectory(bench)
add_subdirectory(ctl)
add_subdirectory(skeleton)
add_subdirectory(paas-solve)
