#include "runner/recording.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "util/file.hpp"

namespace dg::runner {

namespace {

// Shortest text that reads back to the same double; nothing for a non-finite one.
std::string field(double x) {
  if (!std::isfinite(x)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

nlohmann::json vec(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

Recording::Recording(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the run folder: " + ec.message());
  states_ = open("states.csv", "t,agent,x,y,z,vx,vy,vz");
  dvs_ = open("dvs.csv", "t,x,y,z,r,alpha");
  safety_ = open("safety.csv", "t,e_dist,min_agent_distance,min_obstacle_clearance");
  events_ = open("events.jsonl", nullptr);
  assignments_ = open("assignments.jsonl", nullptr);
  map_ = open("map.jsonl", nullptr);
}

std::ofstream Recording::open(const std::string& name, const char* header) {
  std::ofstream out(dir_ + "/" + name);
  if (!out) throw std::runtime_error(dir_ + "/" + name + ": cannot write");
  if (header) out << header << '\n';
  return out;
}

void Recording::params(const params::Params& params) {
  if (!util::write_file(dir_ + "/params.yaml", params::to_yaml(params)))
    throw std::runtime_error(dir_ + "/params.yaml: cannot write the parameters");
}

nlohmann::json world_json(const sim::World& world, const Eigen::Vector3d& goal, double agent_radius) {
  nlohmann::json boxes = nlohmann::json::array(), cylinders = nlohmann::json::array();
  for (const auto& b : world.boxes()) boxes.push_back({{"min", vec(b.min)}, {"max", vec(b.max)}});
  for (const auto& c : world.cylinders())
    cylinders.push_back({{"center", {c.center.x(), c.center.y()}}, {"radius", c.radius}, {"z", {c.z0, c.z1}}});
  return {{"bounds", {{"min", vec(world.bounds().min())}, {"max", vec(world.bounds().max())}}},
          {"boxes", boxes},
          {"cylinders", cylinders},
          {"goal", vec(goal)},
          {"agent_radius", agent_radius}};
}

void Recording::world(const sim::World& world, const Eigen::Vector3d& goal, double agent_radius) {
  std::ofstream file(dir_ + "/world.json");
  if (!(file << world_json(world, goal, agent_radius).dump(1) << '\n'))
    throw std::runtime_error(dir_ + "/world.json: cannot write");
}

void Recording::state(double t, int agent, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  states_ << field(t) << ',' << agent;
  for (int i = 0; i < 3; ++i) states_ << ',' << field(p(i));
  for (int i = 0; i < 3; ++i) states_ << ',' << field(v(i));
  states_ << '\n';
}

void Recording::dvs(double t, const formation::Dvs& dvs) {
  dvs_ << field(t);
  for (int i = 0; i < 3; ++i) dvs_ << ',' << field(dvs.p_W(i));
  dvs_ << ',' << field(dvs.r) << ',' << field(dvs.alpha) << '\n';
}

void Recording::safety(double t, double e_dist, double min_agent_distance, double min_obstacle_clearance) {
  safety_ << field(t) << ',' << field(e_dist) << ',' << field(min_agent_distance) << ','
          << field(min_obstacle_clearance) << '\n';
}

void Recording::event(double t, const formation::SwarmEvent& e) {
  nlohmann::json positions = nlohmann::json::array();
  for (const auto& p : e.positions) positions.push_back(vec(p));
  events_ << nlohmann::json{{"t", t},
                            {"id", e.id},
                            {"kind", e.kind == formation::SwarmEvent::Kind::Join ? "join" : "leave"},
                            {"agents", e.agents},
                            {"positions", positions},
                            {"reason", e.reason}}
                 .dump()
          << '\n';
}

void Recording::assignment(double t, const formation::Assignment& a) {
  nlohmann::json slots = nlohmann::json::array();
  for (const auto& s : a.slots) slots.push_back({{"agent", s.agent}, {"offset", vec(s.offset)}});
  assignments_
      << nlohmann::json{{"t", t}, {"seq", a.seq}, {"r", a.r}, {"r0", a.r0}, {"l_s", a.l_s}, {"slots", slots}}.dump()
      << '\n';
}

void Recording::map(double t, const map::OccupancyMap& m) {
  // A few thousand voxels twice a second: mm keeps the lines short and is far below a voxel.
  const auto mm = [](double x) { return std::round(1e3 * x) / 1e3; };
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : m.occupied_centres()) points.push_back({mm(p.x()), mm(p.y()), mm(p.z())});
  map_ << nlohmann::json{{"t", t}, {"resolution", m.grid().resolution}, {"points", points}}.dump() << '\n';
}

void Recording::summary(const metrics::Summary& summary) {
  for (auto* s : {&states_, &dvs_, &safety_, &events_, &assignments_, &map_}) s->flush();
  std::ofstream out(dir_ + "/metrics.json");
  out << metrics::to_json(summary).dump(2) << '\n';
  if (!out) throw std::runtime_error(dir_ + "/metrics.json: cannot write");
}

}  // namespace dg::runner
