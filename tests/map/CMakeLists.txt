dg_add_test(test_map
  SOURCES test_distance_field.cpp test_local_map.cpp test_cloud_filter.cpp test_mapper.cpp test_path_search.cpp
  LIBS dg_map dg_params dg_sim LABELS map)
