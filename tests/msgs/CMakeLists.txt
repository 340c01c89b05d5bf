dg_add_test(test_convert SOURCES test_convert.cpp LIBS dg_msgs dg_msgconv LABELS dds)
