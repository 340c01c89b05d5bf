dg_add_test(test_parallel SOURCES test_parallel.cpp LIBS dg_util LABELS util)
dg_add_test(test_seed SOURCES test_seed.cpp LIBS dg_util LABELS util)
dg_add_test(test_latest_worker SOURCES test_latest_worker.cpp LIBS dg_util LABELS util)
dg_add_test(test_close_pairs SOURCES test_close_pairs.cpp LIBS dg_util LABELS util)
