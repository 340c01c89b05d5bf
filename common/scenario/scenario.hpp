#pragma once
// A mission scenario (design.md §6.2) parsed, resolved and validated into one value: the runner and the
// benchmarks never see YAML. Everything a file can get wrong is reported here as util::ConfigError
// "<file>: <key.path>: <reason>", so no mission starts half-configured.
//
// Resolution rules beyond the YAML itself:
//   - start: agents 0..count-1 take the slots of make_formation(start.formation, count) in slot
//     order; the slot offsets are scaled uniformly in x and y so their y-extent is start.width
//     (layer heights stay in metres) and added to start.center. One agent sits at start.center.
//   - start.formation is a built-in shape name or a shape file; formation.shape_file and file names
//     in start.formation are relative to the scenario file's directory.
//   - events are sorted by t (stable, so same-time events keep file order) and replayed against the
//     agent set: a join of a present id, a leave of an absent id, or a set PAAS cannot form the
//     shape for (fewer agents than layers, or a shape too thin for the count) is an error at that
//     event's key; so is the start count. Event ids (SwarmEvent::id) are 1, 2, ... in timeline order.
//   - limits (limits/limits.hpp, design.md §6.5), each checked before anything is built from the
//     value: agent count and ids, v_max, a_max, widths, the time limit, the number of events and of
//     agents per event, the world's bounds (and the swarm map's grid over them at map.resolution),
//     obstacles and the formation shape's.
//   - safety: start slots and join positions must be clear of obstacles by more than the agent
//     radius and inside the bounds; start slots must be at least l_s = 2·h·r_a apart (closer than
//     that the planner starts in violation of its own spacing); the goal must be inside the bounds
//     and clear of obstacles by more than the radius.
#include "formation/paas.hpp"
#include "formation/shape.hpp"
#include "params/params.hpp"
#include "sim/disturbance.hpp"
#include "sim/world.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace dg::util {
class Yaml;
}

namespace dg::scenario {

// SwarmEvent::reason of the events a scenario plays, and of its start JOIN.
inline constexpr const char* kReasonScenario = "scenario";
inline constexpr const char* kReasonScenarioStart = "scenario start";

// The paper's safety factor h of l_s = 2 h r_a, where a scenario names none.
inline constexpr double kDefaultSafetyFactor = 1.5;

struct AgentSpec {
  int count = 0;        // initial agents, ids 0..count-1
  double radius = 0.0;  // r_a [m]
  double v_max = 0.0;   // [m/s]
  double a_max = 0.0;   // [m/s²]
};

struct TimedEvent {
  double t = 0.0;  // mission seconds from the start
  formation::SwarmEvent event;
};

struct Scenario {
  std::string name;
  std::string file;  // the scenario file, for messages
  std::uint64_t seed = 0;
  double time_scale = 1.0;  // emulation only, in (0, 1]
  AgentSpec agents;
  std::vector<Eigen::Vector3d> start;  // start[i]: agent i, at rest
  formation::Shape shape;              // the desired formation
  double h = 1.5;                      // safety factor of l_s = 2·h·r_a
  double width = 0.0;                  // desired y-extent [m]; 0: PAAS's smallest safe scale
  sim::World world;
  Eigen::Vector3d goal;
  std::vector<TimedEvent> events;  // sorted by t
  double time_limit = 0.0;         // [s]
  // The shipped parameters with the file's `params:` section applied (params/params.hpp).
  params::Params params;
  // What the drones fly unless a command line says (`disturbance:`; sim::kDefaultLevel without it).
  sim::Level disturbance = sim::kDefaultLevel;

  formation::FormationParams formation_params() const;
  double safety_spacing() const { return 2.0 * h * agents.radius; }  // l_s
  // Agent ids present after every event with t <= `t` has been applied (sorted).
  std::vector<int> agents_at(double t) const;
  // Every id the mission ever flies: the start's and the joiners' (sorted).
  std::vector<int> ids() const;
};

// The start rule above for a formation made elsewhere: agent i at slot i's offset, scaled in x and y
// so the y-extent is `width`, around `center`. Throws std::invalid_argument when several slots have
// no extent across y to scale.
std::vector<Eigen::Vector3d> formation_positions(const formation::Formation& formation, const Eigen::Vector3d& center,
                                                 double width);

// Throws util::ConfigError naming the file, the key and the reason.
Scenario load_scenario(const std::string& path);
// `doc` is the whole scenario document; relative shape paths are taken from `base_dir`.
Scenario parse_scenario(const util::Yaml& doc, const std::string& base_dir);

}  // namespace dg::scenario
