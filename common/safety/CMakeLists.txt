# The last line between a plan and its vehicle (design.md §2.4): no DDS, so the runner and dg-sim
# run the same filter.
dg_add_library(dg_safety SOURCES filter.cpp PUBLIC_LIBS Eigen3::Eigen)
