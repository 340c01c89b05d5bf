dg_add_test(test_messages SOURCES test_messages.cpp LIBS dg_msgs dg_msg_pubsub LABELS dds)
dg_add_test(test_transport SOURCES test_transport.cpp LIBS dg_dds LABELS dds)
target_compile_definitions(test_transport PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_transport dg-ctl)
