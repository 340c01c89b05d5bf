# Link emulation's scheduling (delay, jitter, loss, rate); no kernel, no DDS, so tests/netem runs it anywhere.
dg_add_library(dg_netem SOURCES link.cpp)
# dg-netns topologies for dg-latency --link and dg-launch --link.
dg_add_library(dg_netns SOURCES netns.cpp PRIVATE_LIBS dg_util spdlog::spdlog)
target_compile_definitions(dg_netns PRIVATE DG_SOURCE_NETNS="${PROJECT_SOURCE_DIR}/deploy/netem/dg-netns")
