dg_add_test(test_policy SOURCES test_policy.cpp LIBS dg_security dg_dds LABELS security)
target_compile_definitions(test_policy PRIVATE DG_POLICY="${PROJECT_SOURCE_DIR}/deploy/security/policy.yaml")
