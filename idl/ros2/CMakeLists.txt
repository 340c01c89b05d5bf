# ROS 2 message types (dg-ros2's mirrors), generated like ../CMakeLists.txt's: into the build tree, no
# -typeobject. -typeros2 registers them under ROS 2's wire names (nav_msgs::msg::dds_::Odometry_).
# Into gen/ros2/<pkg>/msg, since the headers include each other as "std_msgs/msg/Header.h". One
# fastddsgen run per file, as fastddsgen 2.3 crashes when given several files that include each
# other; each in a folder of its own, whence only its file's output is copied, because a run also
# writes every file its IDL includes and would overwrite another run's output while it compiles.
# Each IDL file includes what it uses, as ROS 2's do, and so has an include guard: Path gets Header
# twice.
# dg_ros2_msg_types: data classes + CDR (fastcdr only); dg_ros2_msg_pubsub: the Fast DDS glue.
set(DG_ROS2_MESSAGES
    builtin_interfaces/msg/Time builtin_interfaces/msg/Duration
    std_msgs/msg/Header std_msgs/msg/ColorRGBA
    geometry_msgs/msg/Point geometry_msgs/msg/Quaternion geometry_msgs/msg/Pose geometry_msgs/msg/PoseStamped
    geometry_msgs/msg/PoseWithCovariance geometry_msgs/msg/Vector3 geometry_msgs/msg/Twist
    geometry_msgs/msg/TwistWithCovariance
    nav_msgs/msg/Odometry nav_msgs/msg/Path
    sensor_msgs/msg/PointField sensor_msgs/msg/PointCloud2 sensor_msgs/msg/CompressedImage
    visualization_msgs/msg/UVCoordinate visualization_msgs/msg/MeshFile visualization_msgs/msg/Marker
    visualization_msgs/msg/MarkerArray)
set(gen_dir ${PROJECT_BINARY_DIR}/gen/ros2)
set(all_idl "")
foreach(m ${DG_ROS2_MESSAGES})
  list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl)
endforeach()
# The same files feed Cyclone's idlc in tests/ros2.
set(DG_ROS2_IDL ${all_idl} CACHE INTERNAL "ROS 2 message IDL files")

set(type_sources "")
set(pubsub_sources "")
foreach(m ${DG_ROS2_MESSAGES})
  get_filename_component(dir ${gen_dir}/${m} DIRECTORY)
  get_filename_component(name ${m} NAME)
  set(run_dir ${PROJECT_BINARY_DIR}/gen/ros2-runs/${m})
  set(files ${name}.cxx ${name}.h ${name}PubSubTypes.cxx ${name}PubSubTypes.h)
  list(TRANSFORM files PREPEND ${run_dir}/ OUTPUT_VARIABLE run_files)
  list(TRANSFORM files PREPEND ${dir}/ OUTPUT_VARIABLE outputs)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${run_dir} ${dir}
    COMMAND ${FASTDDSGEN} -cs -replace -typeros2 -d ${run_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl > ${run_dir}/fastddsgen.log
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${run_files} ${dir}
    DEPENDS ${all_idl}
    COMMENT "fastddsgen: generating ROS 2 ${m}"
    VERBATIM)
  list(APPEND type_sources ${dir}/${name}.cxx)
  list(APPEND pubsub_sources ${dir}/${name}PubSubTypes.cxx)
endforeach()

add_library(dg_ros2_msg_types STATIC ${type_sources})
set_source_files_properties(${type_sources} ${pubsub_sources} PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(dg_ros2_msg_types SYSTEM PUBLIC ${gen_dir})
target_include_directories(dg_ros2_msg_types SYSTEM PUBLIC $<TARGET_PROPERTY:fastrtps,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(dg_ros2_msg_types PUBLIC fastcdr)

add_library(dg_ros2_msg_pubsub STATIC ${pubsub_sources})
target_link_libraries(dg_ros2_msg_pubsub PUBLIC dg_ros2_msg_types fastrtps)
