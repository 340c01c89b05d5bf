dg_add_library(dg_report SOURCES run_folder.cpp view.cpp html.cpp assets.cpp mcap_writer.cpp mcap_export.cpp foxglove.cpp
  PUBLIC_LIBS nlohmann_json::nlohmann_json)
