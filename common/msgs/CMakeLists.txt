# Everything about messages that is not transport. Links the generated types (fastcdr), never Fast DDS.
# dg_msgs: validation and JSON. dg_msgconv: conversion to and from the algorithm types.
dg_add_library(dg_msgs SOURCES validate.cpp json.cpp
  PUBLIC_LIBS dg_msg_types nlohmann_json::nlohmann_json PRIVATE_LIBS dg_limits)
dg_add_library(dg_msgconv SOURCES convert.cpp
  PUBLIC_LIBS dg_msg_types dg_traj dg_formation dg_map)
