dg_add_test(test_netem_link SOURCES test_link.cpp LIBS dg_netem LABELS netem)

# dg-netem, deploy/netem/dg-netns and dg-latency --link in network namespaces of the test's own.
# One at a time: each checks that no topology of dg-latency's is left, and cannot tell whose it is.
dg_add_test(test_netem_netns SOURCES test_netns.cpp LIBS nlohmann_json::nlohmann_json LABELS netem
  LOCK dg_netns)
target_compile_definitions(test_netem_netns PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           DG_NETNS="${PROJECT_SOURCE_DIR}/deploy/netem/dg-netns")
add_dependencies(test_netem_netns dg-latency dg-netem)
