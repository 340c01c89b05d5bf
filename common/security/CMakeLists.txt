# DDS-Security documents from the roles policy (deploy/security/policy.yaml): governance and one
# participant's permissions. No DDS here: dg-keys signs them, dg_dds only points Fast DDS at them.
dg_add_library(dg_security SOURCES policy.cpp make_keystore.cpp PUBLIC_LIBS dg_util dg_limits PRIVATE_LIBS spdlog::spdlog)
target_compile_definitions(dg_security PRIVATE DG_SOURCE_POLICY="${PROJECT_SOURCE_DIR}/deploy/security/policy.yaml")
