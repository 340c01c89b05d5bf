# The shipped parameter file is compiled in, so every binary starts from the same defaults wherever
# it is installed; editing the file re-runs the configure step.
set(default_yaml ${PROJECT_SOURCE_DIR}/deploy/params/default.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_yaml})
file(READ ${default_yaml} DG_DEFAULT_PARAMS)
configure_file(default_params.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_params.cpp @ONLY)
dg_add_library(dg_params SOURCES params.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_params.cpp
  PUBLIC_LIBS dg_guidance dg_planner dg_formation dg_safety dg_sim dg_px4 dg_util PRIVATE_LIBS CLI11::CLI11)
