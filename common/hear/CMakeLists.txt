# DDS readers over runner::SwarmIntake (dg-record, dg-viz): an adapter, so apart from the libraries.
dg_add_library(dg_hear SOURCES swarm_readers.cpp PUBLIC_LIBS dg_dds dg_runner PRIVATE_LIBS dg_msgconv spdlog::spdlog)
