#pragma once
// Every tuned constant of the swarm in one value, read from the parameter file (design.md §6.4).
// The shipped defaults are deploy/params/default.yaml, compiled into every binary so that each
// process, the in-process runner and the benchmarks start from the same values; a file given with
// --params, then a scenario's `params:` section, override any subset of its keys. What a mission
// takes from its scenario (r_a, v_max, a_max, h, width, the ground) is not here.
//
// Every error is a util::ConfigError naming the file, the key and the reason: an unknown key (a
// typo), a wrong type, a value out of its range. A file is applied whole or not at all.
#include <array>
#include <optional>
#include <string>

#include "formation/paas_host.hpp"
#include "guidance/guidance.hpp"
#include "planner/agent_host.hpp"
#include "planner/global_path.hpp"
#include "px4/params.hpp"
#include "safety/filter.hpp"
#include "sim/disturbance.hpp"
#include "sim/lidar.hpp"
#include "sim/vehicle.hpp"

namespace CLI {
class App;
}

namespace dg::util {
class Yaml;
}

namespace dg::params {

struct Params {
  formation::FormationParams paas;    // r_agent, h and width are the mission's
  formation::Liveness paas_liveness;  // when dg-paas takes a drone as gone
  guidance::GuidanceParams guidance;  // r_agent is the mission's
  double guidance_rate_hz, guidance_lead_s;
  double guidance_unheard_restart_s;  // util::PeerWatch's window
  planner::AgentParams agent;         // r_a, v_max, a_max and ground_z are the mission's
  planner::HostParams host;
  // m dg-agent adds to agent.planner.swarm_margin: between processes a neighbour's new plan arrives
  // a lead, a delivery and a solve later than in the runner, which hands it over at once.
  double swarm_margin_between_processes;
  planner::GlobalPathParams global_path;              // the SF baseline; r_a is the mission's
  double map_resolution, map_max_range, map_rate_hz;  // the swarm map (dg-mapper)
  sim::LidarParams lidar;                             // seed is per drone
  sim::VehicleParams vehicle;  // the second-order model's loop; model, noise and seed are per run
  safety::Sizing safety;       // the last-line filter; distances, braking and gust are the mission's and level's
  // The named levels, in sim::kLevels order: sim::flight puts one on `vehicle`.
  std::array<sim::LevelParams, sim::kLevels.size()> disturbance;
  px4::BridgeParams px4_bridge;        // dg-px4 (docs/px4.md)
  px4::AutopilotParams px4_autopilot;  // the emulated PX4 of dg-sim --px4

  const sim::LevelParams& level(sim::Level l) const { return disturbance[static_cast<std::size_t>(l)]; }
  // The radius every planner (PAAS's spacing, the DVS, each drone's plan) keeps around a drone of
  // radius r_a flying at `l`; the metrics count collisions at r_a itself.
  double planning_radius(double r_a, sim::Level l) const { return r_a + level(l).margin; }
  // The last-line filter of a drone of radius r_a and acceleration limit a_max on `flight`: none
  // for the ideal vehicle, which flies the plan exactly with no loop to correct. The runner and
  // dg-sim size theirs here.
  std::optional<safety::FilterParams> guard(const sim::Flight& flight, double r_a, double a_max) const;
};

// The shipped defaults.
const Params& defaults();

// `base` with the keys of `doc` (a map, or null for none) applied; `doc`'s file names the errors.
Params apply(const Params& base, const util::Yaml& doc);
// `base` with a parameter file applied; an empty name applies none.
Params load(const Params& base, const std::string& file);
// The whole value as a parameter file: load(defaults(), a file holding it) gives it back.
std::string to_yaml(const Params& params);

// Adds --disturbance LEVEL (a name of sim::kLevels) into `level`; `default_text` says what flies
// without it.
void add_disturbance_option(CLI::App& app, std::optional<sim::Level>& level, const std::string& default_text);

}  // namespace dg::params
