# The only library that includes Fast DDS: participants from the profile XML (deploy/qos), the topic
# table with its QoS, typed writers and validating readers that measure how their samples arrive.
dg_add_library(dg_dds SOURCES topics.cpp node.cpp delivery.cpp wire_topic.cpp
  PUBLIC_LIBS dg_util dg_msgs nlohmann_json::nlohmann_json PRIVATE_LIBS dg_msg_pubsub dg_security)
target_compile_definitions(dg_dds PRIVATE DG_SOURCE_QOS_DIR="${PROJECT_SOURCE_DIR}/deploy/qos")
