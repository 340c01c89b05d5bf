# Absurd input (docs/design.md §6.5): every file, sample and flag beyond a limit is refused, naming
# its bound, before it costs time or memory. Label `faults`: `ctest -L faults`.
dg_add_test(test_faults
  SOURCES test_files.cpp test_samples.cpp test_limits_table.cpp test_command_lines.cpp
  LIBS dg_scenario dg_formation dg_msgs dg_util
  LABELS faults)
target_compile_definitions(test_faults PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  DG_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(test_faults dg-run dg-agent dg-ctl dg-paas-solve dg-bench dg-ros2)
