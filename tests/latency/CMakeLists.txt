# Not beside the launch tests (lock dds_shm): a service they kill leaves shared memory that nobody
# holds until its dg-launch cleans up, and the leftover check here cannot tell whose it is.
dg_add_test(test_latency SOURCES test_latency.cpp LIBS dg_latency_stats dg_util LABELS latency LOCK dds_shm)
target_compile_definitions(test_latency PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_latency dg-latency dg-keys)
