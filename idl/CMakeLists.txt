# Message types, generated at build time into the build tree (never committed).
# dg_msg_types: plain data classes + CDR (fastcdr only) — what converters and validators use.
# dg_msg_pubsub: the Fast DDS TopicDataType glue — only common/dds links it.
# No -typeobject: with Fast DDS 2.9.1 it crashes writers of types with sequences.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(DG_MESSAGES Common Odometry PointCloud AgentTrajectory DvsTrajectory OccupancyMap SwarmEvent
    FormationShape FormationAssignment MissionGoal)
set(gen_dir ${PROJECT_BINARY_DIR}/gen/msg)
set(idl_files "")
set(type_sources "")
set(pubsub_sources "")
foreach(m ${DG_MESSAGES})
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl)
  list(APPEND type_sources ${gen_dir}/${m}.cxx)
  list(APPEND pubsub_sources ${gen_dir}/${m}PubSubTypes.cxx)
endforeach()
set(outputs ${type_sources} ${pubsub_sources})
foreach(m ${DG_MESSAGES})
  list(APPEND outputs ${gen_dir}/${m}.h ${gen_dir}/${m}PubSubTypes.h)
endforeach()
add_custom_command(
  OUTPUT ${outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_files} > ${gen_dir}/fastddsgen.log
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: generating message types"
  VERBATIM)

add_library(dg_msg_types STATIC ${type_sources})
# Generated code is not ours to warning-clean.
set_source_files_properties(${type_sources} ${pubsub_sources} PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(dg_msg_types SYSTEM PUBLIC ${PROJECT_BINARY_DIR}/gen ${gen_dir})
# The types include fastrtps/utils/fixed_size_string.hpp (header only); fastrtps itself is not linked.
target_include_directories(dg_msg_types SYSTEM PUBLIC $<TARGET_PROPERTY:fastrtps,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(dg_msg_types PUBLIC fastcdr)

add_library(dg_msg_pubsub STATIC ${pubsub_sources})
target_link_libraries(dg_msg_pubsub PUBLIC dg_msg_types fastrtps)
add_subdirectory(ros2)
add_subdirectory(px4)
