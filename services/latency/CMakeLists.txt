# dg-latency; its statistics and plot are a library so tests/latency checks them without DDS.
dg_add_library(dg_latency_stats SOURCES stats.cpp PUBLIC_LIBS nlohmann_json::nlohmann_json PRIVATE_LIBS dg_util)
target_include_directories(dg_latency_stats PUBLIC ${PROJECT_SOURCE_DIR}/services)

add_executable(dg-latency main.cpp ping.cpp peer.cpp)
target_link_libraries(dg-latency PRIVATE dg_latency_stats dg_netem dg_netns dg_dds dg_security CLI11::CLI11)
add_dependencies(dg-latency dg-keys)
# --link starts dg-netem in the namespaces.
add_dependencies(dg-latency dg-netem)
