dg_add_library(dg_util SOURCES yaml.cpp clock.cpp env.cpp process.cpp progress.cpp parallel.cpp shm.cpp file.cpp percentile.cpp
  seed.cpp close_pairs.cpp peer_watch.cpp
  PUBLIC_LIBS dg_limits Eigen3::Eigen yaml-cpp spdlog::spdlog Threads::Threads PRIVATE_LIBS CLI11::CLI11)
