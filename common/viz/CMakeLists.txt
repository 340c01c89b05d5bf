# Boost.Beast is header only (Debian's libboost-dev); it stays in server.cpp.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
dg_add_library(dg_viz SOURCES server.cpp live.cpp
  PUBLIC_LIBS dg_report dg_runner
  PRIVATE_LIBS Boost::boost Threads::Threads spdlog::spdlog nlohmann_json::nlohmann_json)
