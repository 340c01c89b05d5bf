dg_add_test(test_paas_service SOURCES test_paas_service.cpp LIBS dg_dds dg_msgconv LABELS formation)
target_compile_definitions(test_paas_service PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_paas_service dg-paas)

# Its own binary: the test forks a stand-in planner process before any DDS entity exists in it.
dg_add_test(test_paas_fault SOURCES test_paas_fault.cpp LIBS dg_dds dg_msgconv dg_util LABELS formation)
target_compile_definitions(test_paas_fault PRIVATE DG_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(test_paas_fault dg-paas)
