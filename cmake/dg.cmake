# dg_add_test(NAME SOURCES a.cpp ... LIBS lib ... LABELS label)
# One GoogleTest binary; every TEST becomes its own ctest entry carrying the label. One label only:
# gtest_discover_tests splits a list into separate property arguments.
# LOCK: a ctest RESOURCE_LOCK, for tests that must not run beside each other.
function(dg_add_test name)
  cmake_parse_arguments(T "" "LABELS;LOCK" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support/*.hpp
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(T_LOCK)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${T_LABELS}" TIMEOUT 300
      RESOURCE_LOCK "${T_LOCK}")
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${T_LABELS}" TIMEOUT 300)
  endif()
endfunction()

# dg_add_library(NAME SOURCES ... PUBLIC_LIBS ... PRIVATE_LIBS ...)
# Static library with the common/ include root, so headers read #include "traj/minco.hpp".
function(dg_add_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/common)
  target_link_libraries(${name} PUBLIC ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
endfunction()

# dg_ros2_layout_types(NAME LABEL MESSAGES pkg/msg/Type ...)
# Message types written in ROS 2's IDL layout (<pkg>/msg/<Type>.idl in the calling folder), generated
# into the build tree like idl/CMakeLists.txt's, with no -typeobject; -typeros2 registers them under
# ROS 2's wire names (nav_msgs::msg::dds_::Odometry_). Into gen/NAME/<pkg>/msg, since the headers
# include each other as "std_msgs/msg/Header.h". One fastddsgen run per file, as fastddsgen 2.3
# crashes when given several files that include each other; each in a folder of its own, whence only
# its file's output is copied, because a run also writes every file its IDL includes and would
# overwrite another run's output while it compiles. Makes dg_NAME_msg_types (data classes + CDR,
# fastcdr only) and dg_NAME_msg_pubsub (the Fast DDS glue), and the cache variable DG_<NAME>_IDL of
# the IDL files, which the Cyclone DDS wire tests give to idlc.
function(dg_ros2_layout_types name label)
  cmake_parse_arguments(R "" "" "MESSAGES" ${ARGN})
  set(gen_dir ${PROJECT_BINARY_DIR}/gen/${name})
  set(all_idl "")
  foreach(m ${R_MESSAGES})
    list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl)
  endforeach()
  string(TOUPPER ${name} upper)
  set(DG_${upper}_IDL ${all_idl} CACHE INTERNAL "${label} message IDL files")

  set(type_sources "")
  set(pubsub_sources "")
  foreach(m ${R_MESSAGES})
    get_filename_component(dir ${gen_dir}/${m} DIRECTORY)
    get_filename_component(type ${m} NAME)
    set(run_dir ${PROJECT_BINARY_DIR}/gen/${name}-runs/${m})
    set(files ${type}.cxx ${type}.h ${type}PubSubTypes.cxx ${type}PubSubTypes.h)
    list(TRANSFORM files PREPEND ${run_dir}/ OUTPUT_VARIABLE run_files)
    list(TRANSFORM files PREPEND ${dir}/ OUTPUT_VARIABLE outputs)
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${run_dir} ${dir}
      COMMAND ${FASTDDSGEN} -cs -replace -typeros2 -d ${run_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
              ${CMAKE_CURRENT_SOURCE_DIR}/${m}.idl > ${run_dir}/fastddsgen.log
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${run_files} ${dir}
      DEPENDS ${all_idl}
      COMMENT "fastddsgen: generating ${label} ${m}"
      VERBATIM)
    list(APPEND type_sources ${dir}/${type}.cxx)
    list(APPEND pubsub_sources ${dir}/${type}PubSubTypes.cxx)
  endforeach()

  add_library(dg_${name}_msg_types STATIC ${type_sources})
  set_source_files_properties(${type_sources} ${pubsub_sources} PROPERTIES COMPILE_OPTIONS "-w")
  target_include_directories(dg_${name}_msg_types SYSTEM PUBLIC ${gen_dir})
  target_include_directories(dg_${name}_msg_types SYSTEM PUBLIC $<TARGET_PROPERTY:fastrtps,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(dg_${name}_msg_types PUBLIC fastcdr)
  add_library(dg_${name}_msg_pubsub STATIC ${pubsub_sources})
  target_link_libraries(dg_${name}_msg_pubsub PUBLIC dg_${name}_msg_types fastrtps)
endfunction()
