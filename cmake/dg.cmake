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
