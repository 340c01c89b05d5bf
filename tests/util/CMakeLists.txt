dg_add_test(test_parallel SOURCES test_parallel.cpp LIBS dg_util LABELS util)
