dg_add_library(dg_util SOURCES yaml.cpp clock.cpp process.cpp
  PUBLIC_LIBS yaml-cpp spdlog::spdlog PRIVATE_LIBS CLI11::CLI11)
