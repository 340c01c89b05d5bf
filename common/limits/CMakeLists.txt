# The one table of input bounds; no dependencies, so the message validators take it too.
dg_add_library(dg_limits SOURCES limits.cpp)
