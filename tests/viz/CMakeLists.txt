dg_add_test(test_viz SOURCES test_viz.cpp LIBS dg_viz LABELS viz)

# dg-viz as its clients see it: the protocol with no mission (protocol.test.cjs), and a mission
# flown by dg-launch --viz, watched by three Foxglove clients and the live page in headless
# Chromium (live.test.cjs). Each test has a port and a domain of its own.
set(env NODE_PATH=${DG_NODE_MODULES} DG_VIZ=$<TARGET_FILE:dg-viz> DG_LAUNCH=$<TARGET_FILE:dg-launch>
  DG_SCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/triangle3-join.yaml DG_TMP=${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME viz_protocol COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/protocol.test.cjs)
set_tests_properties(viz_protocol PROPERTIES ENVIRONMENT "${env};DG_VIZ_PORT=18765;DG_VIZ_DOMAIN=231" LABELS viz
  TIMEOUT 60)
add_test(NAME viz_live COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/live.test.cjs)
set_tests_properties(viz_live PROPERTIES ENVIRONMENT "${env};DG_VIZ_PORT=18766" LABELS viz TIMEOUT 180)
