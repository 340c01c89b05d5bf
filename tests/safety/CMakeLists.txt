dg_add_test(test_safety SOURCES test_filter.cpp LIBS dg_safety LABELS safety)
