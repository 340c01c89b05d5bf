#include "sim/disturbance.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "util/seed.hpp"

namespace dg::sim {

const char* to_string(Level level) {
  switch (level) {
    case Level::Ideal:
      return "ideal";
    case Level::Indoor:
      return "indoor";
    case Level::Outdoor:
      return "outdoor";
    case Level::Gusty:
      return "gusty";
  }
  return "?";
}

std::optional<Level> parse_level(const std::string& name) {
  for (const Level l : kLevels)
    if (name == to_string(l)) return l;
  return std::nullopt;
}

const char* to_string(VehicleParams::Model model) {
  return model == VehicleParams::Model::Ideal ? "ideal" : "second-order";
}

std::optional<VehicleParams::Model> parse_model(const std::string& name) {
  for (const auto m : {VehicleParams::Model::Ideal, VehicleParams::Model::SecondOrder})
    if (name == to_string(m)) return m;
  return std::nullopt;
}

Flight flight(const VehicleParams& loop, const LevelParams& level, std::optional<VehicleParams::Model> model,
              std::optional<double> accel_noise) {
  Flight f{loop, level.disturbance};
  f.vehicle.model = model.value_or(level.model);
  f.vehicle.accel_noise = accel_noise.value_or(level.accel_noise);
  return f;
}

Vehicle make_vehicle(const Flight& flight, std::uint64_t seed, int id, const Eigen::Vector3d& hover,
                     std::int64_t t_ns) {
  VehicleParams vehicle = flight.vehicle;
  vehicle.seed = util::stream_seed(seed, id, util::kVehicleStream);
  DisturbanceParams disturbance = flight.disturbance;
  disturbance.seed = util::stream_seed(seed, id, util::kDisturbanceStream);
  disturbance.swarm_seed = util::swarm_stream_seed(seed, util::kDisturbanceStream);
  return Vehicle(hover, t_ns, vehicle, disturbance);
}

HoverError hover_error(const Flight& flight, std::uint64_t seed, int drones, double seconds) {
  constexpr std::int64_t kSample = 10'000'000, kSettle = 5'000'000'000;  // ns
  std::vector<Vehicle> vehicles;
  std::vector<Eigen::Vector3d> hover;
  for (int id = 0; id < drones; ++id) {
    hover.emplace_back(3.0 * id, 0.0, 1.5);
    vehicles.push_back(make_vehicle(flight, seed, id, hover.back(), 0));
  }
  HoverError out;
  double sum2 = 0.0, relative2 = 0.0, localisation2 = 0.0;
  long n = 0, pairs = 0;
  const auto end = kSettle + static_cast<std::int64_t>(std::llround(seconds * 1e9));
  for (std::int64_t t = kSample; t <= end; t += kSample) {
    for (Vehicle& v : vehicles) v.advance(t);
    if (t < kSettle) continue;
    Eigen::Vector3d previous;
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const Eigen::Vector3d e = vehicles[i].state().p - hover[i];
      sum2 += e.squaredNorm();
      out.max = std::max(out.max, e.norm());
      localisation2 += (vehicles[i].estimate().p - vehicles[i].state().p).squaredNorm();
      ++n;
      if (i > 0) {
        relative2 += (e - previous).squaredNorm();
        ++pairs;
      }
      previous = e;
    }
  }
  out.rms = std::sqrt(sum2 / static_cast<double>(n));
  out.per_axis_rms = out.rms / std::sqrt(3.0);
  out.relative_rms = pairs ? std::sqrt(relative2 / static_cast<double>(pairs)) : 0.0;
  out.localisation_rms = std::sqrt(localisation2 / static_cast<double>(n));
  return out;
}

Scan registered_scan(Lidar& lidar, const World& world, const Vehicle& vehicle) {
  Scan scan = lidar.scan(world, vehicle.state().p, Eigen::Quaterniond::Identity());
  if (const std::optional<Eigen::Vector3d> e = vehicle.registration_error()) {
    scan.origin += *e;
    const Eigen::Vector3f ef = e->cast<float>();
    for (Eigen::Vector3f& p : scan.points) p += ef;
  }
  return scan;
}

}  // namespace dg::sim
