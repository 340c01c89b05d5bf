dg_add_test(test_gap SOURCES test_gap.cpp LIBS dg_gapbench LABELS bench)
