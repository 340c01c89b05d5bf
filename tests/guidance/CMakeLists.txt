dg_add_test(test_guidance
  SOURCES test_dvs.cpp test_guidance.cpp test_paas_watch.cpp
  LIBS dg_guidance dg_params LABELS guidance)
