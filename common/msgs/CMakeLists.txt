# Everything about messages that is not transport: validation and JSON (later: conversion to and
# from the algorithm types). Links the generated types (fastcdr) but never Fast DDS.
dg_add_library(dg_msgs SOURCES validate.cpp json.cpp
  PUBLIC_LIBS dg_msg_types nlohmann_json::nlohmann_json)
