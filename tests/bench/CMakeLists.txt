dg_add_test(test_gap SOURCES test_gap.cpp LIBS dg_gapbench LABELS bench)
dg_add_test(test_bench_seeds SOURCES test_seeds.cpp LIBS nlohmann_json::nlohmann_json LABELS bench)
target_compile_definitions(test_bench_seeds PRIVATE DG_BENCH="$<TARGET_FILE:dg-bench>"
  DG_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(test_bench_seeds dg-bench)
dg_add_test(test_bench_scale SOURCES test_scale.cpp LIBS nlohmann_json::nlohmann_json LABELS bench)
target_compile_definitions(test_bench_scale PRIVATE DG_BENCH="$<TARGET_FILE:dg-bench>")
add_dependencies(test_bench_scale dg-bench)
