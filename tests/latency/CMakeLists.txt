dg_add_test(test_latency SOURCES test_latency.cpp LIBS dg_latency_stats LABELS latency)
target_compile_definitions(test_latency PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_latency dg-latency)
