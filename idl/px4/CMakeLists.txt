# PX4's message types (dg-px4 and the emulated PX4 of dg-sim --px4, docs/px4.md), generated as
# ../ros2's are: -typeros2 registers them under the names PX4's uXRCE-DDS client gives them
# (px4_msgs::msg::dds_::VehicleOdometry_), into gen/px4/px4_msgs/msg, one fastddsgen run per file.
# dg_px4_msg_types: data classes + CDR (fastcdr only); dg_px4_msg_pubsub: the Fast DDS glue.
set(DG_PX4_MESSAGES
    px4_msgs/msg/VehicleOdometry px4_msgs/msg/VehicleStatus px4_msgs/msg/TrajectorySetpoint
    px4_msgs/msg/OffboardControlMode px4_msgs/msg/VehicleCommand)
set(gen_dir ${PROJECT_BINARY_DIR}/gen/px4)
set(all_idl "")
foreach(m ${DG_PX4_MESSAGES})
  list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl)
endforeach()
# The same files feed Cyclone's idlc in tests/px4.
set(DG_PX4_IDL ${all_idl} CACHE INTERNAL "PX4 message IDL files")

set(type_sources "")
set(pubsub_sources "")
foreach(m ${DG_PX4_MESSAGES})
  get_filename_component(dir ${gen_dir}/${m} DIRECTORY)
  get_filename_component(name ${m} NAME)
  set(run_dir ${PROJECT_BINARY_DIR}/gen/px4-runs/${m})
  set(files ${name}.cxx ${name}.h ${name}PubSubTypes.cxx ${name}PubSubTypes.h)
  list(TRANSFORM files PREPEND ${run_dir}/ OUTPUT_VARIABLE run_files)
  list(TRANSFORM files PREPEND ${dir}/ OUTPUT_VARIABLE outputs)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${run_dir} ${dir}
    COMMAND ${FASTDDSGEN} -cs -replace -typeros2 -d ${run_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl > ${run_dir}/fastddsgen.log
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${run_files} ${dir}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl
    COMMENT "fastddsgen: generating PX4 ${m}"
    VERBATIM)
  list(APPEND type_sources ${dir}/${name}.cxx)
  list(APPEND pubsub_sources ${dir}/${name}PubSubTypes.cxx)
endforeach()

add_library(dg_px4_msg_types STATIC ${type_sources})
set_source_files_properties(${type_sources} ${pubsub_sources} PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(dg_px4_msg_types SYSTEM PUBLIC ${gen_dir})
target_include_directories(dg_px4_msg_types SYSTEM PUBLIC $<TARGET_PROPERTY:fastrtps,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(dg_px4_msg_types PUBLIC fastcdr)

add_library(dg_px4_msg_pubsub STATIC ${pubsub_sources})
target_link_libraries(dg_px4_msg_pubsub PUBLIC dg_px4_msg_types fastrtps)
