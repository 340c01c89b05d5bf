// dg-mapper: aggregates the outline agents' FoV clouds into the swarm's OctoMap (paper II-C).
#include <CLI/CLI.hpp>

#include "limits/limits.hpp"
#include "params/params.hpp"
#include "mapper/mapper_node.hpp"
#include "sim/world.hpp"
#include "util/yaml.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-mapper: OctoMap from dg/swarm/cloud, published on dg/map/occupancy"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::mapper::Options options;
  std::vector<double> bounds{-20, -10, 0, 20, 10, 4};
  app.add_option("--bounds", bounds, "mapped box xmin,ymin,zmin,xmax,ymax,zmax, m")
      ->delimiter(',')
      ->expected(6)
      ->check(CLI::Range(-dg::limits::kMaxWorldCoordinate, dg::limits::kMaxWorldCoordinate))
      ->capture_default_str();
  std::string scenario;
  app.add_option("--scenario", scenario, "take the bounds from this scenario's world (instead of --bounds)");
  std::string params_file;
  dg::util::add_params_option(app, params_file);
  app.add_option("--delivery", options.delivery_out,
                 "at exit, write how the clouds arrived here (received, lost, latency, stalls; JSON) to this file");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  options.map.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(bounds[0], bounds[1], bounds[2]),
                                           Eigen::Vector3d(bounds[3], bounds[4], bounds[5]));
  return dg::util::run_main("dg-mapper", process, [&] {
    if (!scenario.empty())
      options.map.bounds = dg::sim::World::from_yaml(dg::util::Yaml::load_file(scenario)["world"]).bounds();
    const dg::params::Params p = dg::params::load(dg::params::defaults(), params_file);
    options.map.resolution = p.map_resolution;
    options.map.max_range = p.map_max_range;
    options.rate_hz = p.map_rate_hz;
    return dg::mapper::run(options);
  });
}
