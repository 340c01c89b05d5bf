#include "viz/live.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace dg::viz {

namespace {

namespace fg = report::foxglove;

constexpr int kSafetyEvery = 5;  // 100 Hz samples per /safety message

report::Vec3 vec(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
// The worse of two distances, a non-finite one (nothing measured) losing to any other.
double closer(double a, double b) { return std::isfinite(a) && (!std::isfinite(b) || a < b) ? a : b; }

}  // namespace

void LiveChannels::world(const report::World& w) { publish_(fg::kWorld, 0, fg::world_scene(w).dump(), 0); }

void LiveChannels::map(double t, const map::OccupancyMap& m) {
  std::vector<report::Vec3> points;
  for (const auto& p : m.occupied_centres()) points.push_back(vec(p));
  publish_(fg::kMap, fg::to_ns(t), fg::point_cloud(fg::to_ns(t), points).dump(), 0);
}

void LiveChannels::state(double t, int agent, const Eigen::Vector3d& p, const Eigen::Vector3d&) {
  {
    std::lock_guard<std::mutex> lock(drones_mutex_);
    if (frame_t_ != t) flying_.clear(), frame_t_ = t;
    flying_.insert(agent);
  }
  // A finished second: every drone's strip of it, in one scene.
  const long second = static_cast<long>(std::floor(t));
  if (second > second_) {
    nlohmann::json entities = nlohmann::json::array();
    for (auto& [id, strip] : strips_)
      if (!strip.empty()) {
        entities.push_back(fg::path_entity(fg::to_ns(second_ + 1.0), id, second_, strip));
        last_point_[id] = strip.back();
        strip.clear();
      }
    if (!entities.empty()) publish_(fg::kPaths, fg::to_ns(second_ + 1.0), fg::scene(entities).dump(), 0);
    second_ = second;
  }
  auto& strip = strips_[agent];
  if (strip.empty() && last_point_.count(agent)) strip.push_back(last_point_[agent]);
  strip.push_back(vec(p));
}

void LiveChannels::drones(double t, const std::map<int, runner::DroneState>& states, std::int64_t origin_wall_ns) {
  std::lock_guard<std::mutex> lock(drones_mutex_);
  std::vector<std::pair<int, report::Vec3>> shown;
  std::set<int> now, gone;
  for (const auto& [id, s] : states)
    if (flying_.count(id)) shown.emplace_back(id, vec(s.p)), now.insert(id);
  std::set_difference(shown_.begin(), shown_.end(), now.begin(), now.end(), std::inserter(gone, gone.end()));
  const std::uint64_t ns = fg::to_ns(t);
  publish_(fg::kDrones, ns, fg::drones_scene(ns, shown, agent_radius_, gone).dump(), origin_wall_ns);
  shown_ = std::move(now);
}

void LiveChannels::dvs(double t, const formation::Dvs& d) {
  publish_(fg::kDvs, fg::to_ns(t), fg::dvs_message(t, vec(d.p_W), d.r, d.alpha).dump(), 0);
}

void LiveChannels::safety(double t, double e_dist, double min_agent_distance, double min_obstacle_clearance) {
  if (worst_.samples == 0) {
    worst_ = {t, e_dist, min_agent_distance, min_obstacle_clearance, 0};
  } else {
    worst_.e_dist = std::max(worst_.e_dist, e_dist);
    worst_.agent = closer(worst_.agent, min_agent_distance);
    worst_.obstacle = closer(worst_.obstacle, min_obstacle_clearance);
  }
  if (++worst_.samples < kSafetyEvery) return;
  publish_(fg::kSafety, fg::to_ns(t),
           fg::safety_message(t, worst_.e_dist, worst_.agent, worst_.obstacle, agent_radius_).dump(), 0);
  worst_.samples = 0;
}

void LiveChannels::event(double t, const formation::SwarmEvent& e) {
  report::Event out{t, e.id, e.kind == formation::SwarmEvent::Kind::Join ? "join" : "leave", e.agents, {}};
  for (const auto& p : e.positions) out.positions.push_back(vec(p));
  publish_(fg::kEvents, fg::to_ns(t), fg::event_message(out).dump(), 0);
}

}  // namespace dg::viz
