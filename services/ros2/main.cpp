// dg-ros2: the swarm as ROS 2 topics, for `ros2 topic echo` and RViz 2 (docs/ros2.md).
#include <CLI/CLI.hpp>

#include "ros2/ros2_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "dg-ros2: mirrors the drones' odometry and plans, the swarm map and the formation as ROS 2 topics "
      "(/dg/drone_<id>/odom, /dg/drone_<id>/path, /dg/map, /dg/formation)"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::ros2_node::Options options;
  app.add_option("--rate", options.rate_hz, "most samples per second of each mirror and drone, Hz")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--path-poses", options.path_poses, "poses of a plan's nav_msgs/Path")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000));
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-ros2", process, [&] { return dg::ros2_node::run(options); });
}
