#pragma once
// The named disturbance levels (design.md §4.8): how far a simulated drone is from the ideal one,
// in tracking, wind, localisation and odometry delay, chosen with --disturbance or a scenario's
// `disturbance:` key. Their numbers are in the parameter file (`disturbance:`); this is what the
// runner and dg-sim build a drone's vehicle from, one code path.
#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "sim/lidar.hpp"
#include "sim/vehicle.hpp"
#include "sim/world.hpp"

namespace dg::sim {

enum class Level { Ideal, Indoor, Outdoor, Gusty };
inline constexpr std::array<Level, 4> kLevels = {Level::Ideal, Level::Indoor, Level::Outdoor, Level::Gusty};
// What flies when nothing names a level: a real vehicle outdoors, which the planners' error budget
// and the last-line filter are sized for (design.md §4.6). `ideal` is the plan exactly.
inline constexpr Level kDefaultLevel = Level::Outdoor;

const char* to_string(Level level);  // "ideal", "indoor", "outdoor", "gusty"
std::optional<Level> parse_level(const std::string& name);
const char* to_string(VehicleParams::Model model);  // "ideal", "second-order", as --vehicle takes them
std::optional<VehicleParams::Model> parse_model(const std::string& name);

// One level as the parameter file gives it. Its tracking model and white noise fly on the loop of
// the file's `vehicle:` (omega, zeta, lag, step): one airframe and autopilot in every environment.
struct LevelParams {
  VehicleParams::Model model;
  double accel_noise;             // m/s^2/sqrt(Hz), VehicleParams::accel_noise
  DisturbanceParams disturbance;  // its seeds are the run's (make_vehicle)
  // m the planners add to r_a at this level (params::Params::planning_radius): the error budget.
  double margin;
};

// A drone's localisation error per axis, drift and white noise together (m): what the safety
// filter's distances allow for (safety::size_filter).
inline double position_sigma(const DisturbanceParams& d) {
  return std::hypot(d.localisation.drift, d.localisation.position_noise);
}

// What every drone of a run flies; its seeds are set per drone by make_vehicle.
struct Flight {
  VehicleParams vehicle;
  DisturbanceParams disturbance;
};

// `level` on the `loop`, with a command line's --vehicle and --accel-noise over its model and its
// white noise.
Flight flight(const VehicleParams& loop, const LevelParams& level, std::optional<VehicleParams::Model> model = {},
              std::optional<double> accel_noise = {});

// Drone `id`'s vehicle in a run of `seed`, hovering at `hover` from t_ns: its own streams
// (util::stream_seed, whatever the order drones join in), and the swarm's shared gust. Throws as the
// Vehicle does.
Vehicle make_vehicle(const Flight& flight, std::uint64_t seed, int id, const Eigen::Vector3d& hover, std::int64_t t_ns);

// A level's hover, measured: `drones` vehicles of a run of `seed` at rest on hover points 3 m apart
// for `seconds` after a 5 s settling, sampled every 10 ms (dg-bench disturbance, design.md §4.8).
struct HoverError {
  double per_axis_rms = 0.0;      // m: the true position against the hover point, per axis
  double rms = 0.0, max = 0.0;    // m: its norm's RMS and largest
  double relative_rms = 0.0;      // m: the norm of the difference of two neighbours' errors: separation
  double localisation_rms = 0.0;  // m: the odometry's position against the truth
};
HoverError hover_error(const Flight& flight, std::uint64_t seed, int drones, double seconds);

// A scan from where the vehicle truly is, registered as its LiDAR odometry would: at the estimated
// position, so its points (and the maps made of them) are off by the vehicle's localisation error.
Scan registered_scan(Lidar& lidar, const World& world, const Vehicle& vehicle);

}  // namespace dg::sim
