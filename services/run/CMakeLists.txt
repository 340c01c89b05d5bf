add_executable(dg-run main.cpp)
target_link_libraries(dg-run PRIVATE CLI11::CLI11 spdlog::spdlog dg_runner dg_util)
