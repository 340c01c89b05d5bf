add_executable(dg-paas-solve main.cpp)
target_link_libraries(dg-paas-solve PRIVATE dg_formation dg_util CLI11::CLI11 nlohmann_json::nlohmann_json)
