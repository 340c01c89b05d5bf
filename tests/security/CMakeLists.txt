dg_add_test(test_policy SOURCES test_policy.cpp LIBS dg_security dg_dds LABELS security)
target_compile_definitions(test_policy PRIVATE DG_POLICY="${PROJECT_SOURCE_DIR}/deploy/security/policy.yaml")
dg_add_test(test_keys SOURCES test_keys.cpp LIBS dg_security LABELS security)
target_compile_definitions(test_keys PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_keys dg-keys)

# The other side of test_secure_dds: a process that writes as the identity its environment names.
add_executable(secure-peer secure_peer.cpp)
target_include_directories(secure-peer PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(secure-peer PRIVATE dg_dds dg_msg_pubsub)
dg_add_test(test_secure_dds SOURCES test_secure_dds.cpp LIBS dg_dds dg_msg_pubsub dg_security LABELS security)
target_compile_definitions(test_secure_dds PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_secure_dds dg-keys secure-peer)
