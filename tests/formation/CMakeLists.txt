dg_add_test(test_formation
  SOURCES test_geometry.cpp test_shape.cpp test_assignment.cpp test_partition.cpp test_paas.cpp test_paas_host.cpp
          test_outline.cpp test_dvs.cpp
  LIBS dg_formation dg_util
  LABELS formation)
target_compile_definitions(test_formation PRIVATE DG_SHAPES_DIR="${PROJECT_SOURCE_DIR}/deploy/shapes")
