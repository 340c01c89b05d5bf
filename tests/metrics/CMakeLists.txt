dg_add_test(test_metrics SOURCES test_metrics.cpp LIBS dg_metrics LABELS metrics)
