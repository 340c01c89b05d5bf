dg_add_test(test_guidance
  SOURCES test_dvs.cpp test_guidance.cpp
  LIBS dg_guidance dg_params LABELS guidance)
