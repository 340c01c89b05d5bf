# Link emulation's scheduling (delay, jitter, loss, rate); no kernel, no DDS, so tests/netem runs it anywhere.
dg_add_library(dg_netem SOURCES link.cpp)
