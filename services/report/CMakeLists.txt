add_executable(dg-report main.cpp)
target_link_libraries(dg-report PRIVATE dg_report dg_util CLI11::CLI11 spdlog::spdlog)
# The viewer bundle and Foxglove's schemas that dg-report reads at run time (web/report).
add_dependencies(dg-report dg_report_web)
