#include "scenario/scenario.hpp"

#include "limits/limits.hpp"
#include "map/occupancy_map.hpp"
#include "util/yaml.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dg::scenario {
namespace {

namespace fs = std::filesystem;

// Short form ("12", "0.15"), unlike std::to_string's fixed six decimals.
std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Eigen::Vector3d vec3(const util::Yaml& y) {
  const auto v = y.as<std::vector<double>>();
  if (v.size() != 3) y.fail("expected [x, y, z]");
  return {v[0], v[1], v[2]};
}

double positive(const util::Yaml& y) {
  const double v = y.as<double>();
  if (!(v > 0.0)) y.fail("must be > 0, got " + num(v));
  return v;
}

// In (0, bound], the bound one of limits/limits.hpp.
double positive_at_most(const util::Yaml& y, double bound) {
  const double v = positive(y);
  if (v > bound) y.fail(limits::number(v) + " is above the limit of " + limits::number(bound));
  return v;
}

std::string describe(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

bool is_builtin(const std::string& name) {
  const auto& names = formation::builtin_shape_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

formation::FormationParams params_for(const formation::FormationParams& paas, double r_agent, double h,
                                      double width = 0.0) {
  formation::FormationParams p = paas;
  p.r_agent = r_agent;
  p.h = h;
  p.width = width;
  return p;
}

// A name that is not a built-in is a file relative to the scenario. Shape problems (including
// ConfigErrors naming the shape file) are reported at the scenario key that named the shape.
formation::Shape shape_at(const util::Yaml& key, const std::string& name_or_path, const std::string& base_dir) {
  const std::string resolved = is_builtin(name_or_path) || fs::path(name_or_path).is_absolute()
                                   ? name_or_path
                                   : (fs::path(base_dir) / name_or_path).string();
  try {
    return formation::load_shape(resolved);
  } catch (const std::exception& e) {
    key.fail(e.what());
  }
}

// Clear of every obstacle by more than the agent radius, inside the mission box.
void require_free(const util::Yaml& key, const sim::World& world, const Eigen::Vector3d& p, double radius,
                  const std::string& what) {
  if (!world.bounds().contains(p)) key.fail(what + " " + describe(p) + " is outside the world bounds");
  const double d = world.distance(p);
  if (d < 0.0) key.fail(what + " " + describe(p) + " is inside an obstacle");
  if (!(d > radius))
    key.fail(what + " " + describe(p) + " is " + num(d) + " m from an obstacle, not more than the agent radius " +
             num(radius));
}

AgentSpec parse_agents(const util::Yaml& y) {
  y.only_keys({"count", "radius", "v_max", "a_max", "start"});
  AgentSpec a;
  a.count = y["count"].as<int>();
  if (a.count < 1) y["count"].fail("must be >= 1, got " + std::to_string(a.count));
  if (a.count > limits::kMaxAgents) y["count"].fail(limits::too_many(a.count, limits::kMaxAgents, "agents"));
  a.radius = positive(y["radius"]);
  a.v_max = positive_at_most(y["v_max"], limits::kMaxSpeed);
  a.a_max = positive_at_most(y["a_max"], limits::kMaxAcceleration);
  return a;
}

// Slot offsets of the start formation, scaled so the y-extent is `width`.
std::vector<Eigen::Vector3d> start_positions(const util::Yaml& y, const AgentSpec& agents,
                                             const formation::FormationParams& params, const std::string& base_dir) {
  y.only_keys({"center", "formation", "width"});
  const Eigen::Vector3d center = vec3(y["center"]);
  const util::Yaml shape_key = y["formation"];
  const formation::Shape shape = shape_at(shape_key, shape_key.as<std::string>(), base_dir);
  const double width = positive_at_most(y["width"], limits::kMaxWidth);
  formation::Formation f;
  try {
    f = formation::make_formation(shape, agents.count, params);
  } catch (const std::exception& e) {
    shape_key.fail(e.what());
  }
  try {
    return formation_positions(f, center, width);
  } catch (const std::invalid_argument& e) {
    y["width"].fail(e.what());
  }
}

void check_start(const util::Yaml& start_key, const sim::World& world, const std::vector<Eigen::Vector3d>& start,
                 double radius, double l_s) {
  for (std::size_t i = 0; i < start.size(); ++i) {
    require_free(start_key, world, start[i], radius, "agent " + std::to_string(i) + " starts at");
    for (std::size_t j = 0; j < i; ++j) {
      const double d = (start[i] - start[j]).norm();
      if (d < l_s)
        start_key["width"].fail("agents " + std::to_string(j) + " and " + std::to_string(i) + " start " + num(d) +
                                " m apart, closer than l_s = 2·h·r_a = " + num(l_s) + " m; widen the start formation");
    }
  }
}

// PAAS can form the shape for every agent count the mission reaches (a shape fine at one count may
// be too thin for another, or two of its layers closer than l_s may put two slots on one spot), so
// no event fails only in flight. Each count is solved once.
class Formable {
 public:
  Formable(const formation::Shape& shape, const formation::FormationParams& params) : shape_(shape), params_(params) {}
  void require(const util::Yaml& key, std::size_t n) {
    if (!checked_.insert(n).second) return;
    try {
      formation::make_formation(shape_, static_cast<int>(n), params_);
    } catch (const formation::FormationError& e) {
      key.fail("the formation shape cannot be formed by " + std::to_string(n) + " agents: " + e.what());
    }
  }

 private:
  const formation::Shape& shape_;
  formation::FormationParams params_;
  std::set<std::size_t> checked_;
};

// Parses, orders and replays the events against the agent set.
std::vector<TimedEvent> parse_events(const util::Yaml& y, int initial_count, Formable& formable, double time_limit,
                                     const sim::World& world, double radius, double l_s) {
  std::vector<double> times;
  for (std::size_t i = 0, n = y.size_at_most(limits::kMaxEvents, "events"); i < n; ++i) {
    const util::Yaml e = y.at(i);
    e.only_keys({"t", "join", "leave"});
    const double t = e["t"].as<double>();
    if (t < 0.0 || t > time_limit) e["t"].fail("must be within [0, limits.time = " + num(time_limit) + "]");
    if (e.has("join") == e.has("leave")) e.fail("needs exactly one of 'join' or 'leave'");
    times.push_back(t);
  }
  // Order indices, not Yaml values: assigning a YAML::Node writes through to the document.
  std::vector<std::size_t> order(times.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });

  std::set<int> present;
  for (int i = 0; i < initial_count; ++i) present.insert(i);
  std::vector<TimedEvent> events;
  for (const std::size_t i : order) {
    const util::Yaml key = y.at(i);
    TimedEvent te{times[i], {}};
    te.event.id = events.size() + 1;
    te.event.reason = kReasonScenario;
    if (key.has("join")) {
      const util::Yaml join = key["join"];
      if (join.size_at_most(limits::kMaxEventAgents, "agents") == 0) join.fail("empty join list");
      te.event.kind = formation::SwarmEvent::Kind::Join;
      for (std::size_t k = 0; k < join.size(); ++k) {
        const util::Yaml j = join.at(k);
        j.only_keys({"id", "at"});
        const int id = j["id"].as<int>();
        if (id < 0 || id > limits::kMaxAgentId)
          j["id"].fail("agent ids are 0 to " + std::to_string(limits::kMaxAgentId) + ", got " + std::to_string(id));
        if (!present.insert(id).second)
          j["id"].fail("agent " + std::to_string(id) + " is already in the swarm at t = " + num(te.t));
        const Eigen::Vector3d at = vec3(j["at"]);
        require_free(j["at"], world, at, radius, "joining agent " + std::to_string(id) + " at");
        for (std::size_t m = 0; m < te.event.positions.size(); ++m)
          if ((te.event.positions[m] - at).norm() < l_s)
            j["at"].fail("closer than l_s = " + num(l_s) + " m to joining agent " + std::to_string(te.event.agents[m]));
        te.event.agents.push_back(id);
        te.event.positions.push_back(at);
      }
      if (present.size() > static_cast<std::size_t>(limits::kMaxAgents))
        join.fail("the swarm would have " + limits::too_many(double(present.size()), limits::kMaxAgents, "agents"));
      formable.require(join, present.size());
    } else {
      const util::Yaml leave = key["leave"];
      if (leave.size_at_most(limits::kMaxEventAgents, "agents") == 0) leave.fail("empty leave list");
      te.event.kind = formation::SwarmEvent::Kind::Leave;
      for (std::size_t k = 0; k < leave.size(); ++k) {
        const int id = leave.at(k).as<int>();
        if (present.erase(id) == 0)
          leave.at(k).fail("agent " + std::to_string(id) + " is not in the swarm at t = " + num(te.t));
        te.event.agents.push_back(id);
      }
      formable.require(leave, present.size());
    }
    events.push_back(std::move(te));
  }
  return events;
}

}  // namespace

std::vector<Eigen::Vector3d> formation_positions(const formation::Formation& formation, const Eigen::Vector3d& center,
                                                 double width) {
  const double extent = formation::y_extent(formation);
  if (!(extent > 1e-9 * formation.r0) && formation.slots.size() > 1)
    throw std::invalid_argument("the start formation of " + std::to_string(formation.slots.size()) +
                                " agents has no extent across y to scale");
  const double k = extent > 1e-9 * formation.r0 ? width / extent : 0.0;
  std::vector<Eigen::Vector3d> positions;
  for (const auto& s : formation.slots)
    positions.push_back(center + Eigen::Vector3d(k * s.offset.x(), k * s.offset.y(), s.offset.z()));
  return positions;
}

formation::FormationParams Scenario::formation_params() const {
  return params_for(params.paas, agents.radius, h, width);
}

std::vector<int> Scenario::ids() const {
  std::set<int> all;
  for (int i = 0; i < agents.count; ++i) all.insert(i);
  for (const TimedEvent& e : events)
    if (e.event.kind == formation::SwarmEvent::Kind::Join) all.insert(e.event.agents.begin(), e.event.agents.end());
  return {all.begin(), all.end()};
}

std::vector<int> Scenario::agents_at(double t) const {
  std::set<int> present;
  for (int i = 0; i < agents.count; ++i) present.insert(i);
  for (const TimedEvent& e : events) {
    if (e.t > t) break;
    for (int id : e.event.agents) {
      if (e.event.kind == formation::SwarmEvent::Kind::Join)
        present.insert(id);
      else
        present.erase(id);
    }
  }
  return {present.begin(), present.end()};
}

Scenario load_scenario(const std::string& path) {
  return parse_scenario(util::Yaml::load_file(path), fs::path(path).parent_path().string());
}

Scenario parse_scenario(const util::Yaml& doc, const std::string& base_dir) {
  doc.only_keys({"name", "seed", "time_scale", "agents", "formation", "world", "goal", "events", "limits", "params",
                 "disturbance"});
  const std::string name = doc["name"].as<std::string>();
  const int seed = doc.get<int>("seed", 0);
  if (seed < 0) doc["seed"].fail("expected a non-negative integer");
  const double time_scale = doc.get<double>("time_scale", 1.0);
  if (!(time_scale > 0.0 && time_scale <= 1.0)) doc["time_scale"].fail("must be in (0, 1]");

  params::Params params = doc.has("params") ? params::apply(params::defaults(), doc["params"]) : params::defaults();
  sim::Level disturbance = sim::kDefaultLevel;
  if (doc.has("disturbance")) {
    const auto level = sim::parse_level(doc["disturbance"].as<std::string>());
    if (!level) doc["disturbance"].fail("expected ideal, indoor, outdoor or gusty (the parameter file's levels)");
    disturbance = *level;
  }

  const util::Yaml agents_key = doc["agents"];
  const AgentSpec agents = parse_agents(agents_key);

  const util::Yaml form = doc["formation"];
  form.only_keys({"shape", "shape_file", "h", "width"});
  if (form.has("shape") == form.has("shape_file")) form.fail("needs exactly one of 'shape' or 'shape_file'");
  const util::Yaml shape_key = form.has("shape") ? form["shape"] : form["shape_file"];
  const std::string shape_name = shape_key.as<std::string>();
  if (form.has("shape") && !is_builtin(shape_name))
    shape_key.fail("'" + shape_name + "' is not a built-in shape; use shape_file for a file");
  formation::Shape shape = shape_at(shape_key, shape_name, base_dir);
  const double h = form.get<double>("h", kDefaultSafetyFactor);
  if (!(h >= 1.0)) form["h"].fail("the safety factor must be >= 1");
  const double width = form.has("width") ? positive_at_most(form["width"], limits::kMaxWidth) : 0.0;

  const util::Yaml limits_key = doc["limits"];
  limits_key.only_keys({"time"});
  const double time_limit = positive_at_most(limits_key["time"], limits::kMaxMissionTime);

  sim::World world = sim::World::from_yaml(doc["world"]);
  // The swarm map's dense grid over the box (dg-guidance and the runner plan on it).
  if (const std::string why = map::grid_problem(world.bounds(), params.map_resolution); !why.empty())
    doc["world"]["bounds"].fail("the swarm map's grid (map.resolution " + num(params.map_resolution) + " m): " + why);

  const util::Yaml start_key = agents_key["start"];
  std::vector<Eigen::Vector3d> start =
      start_positions(start_key, agents, params_for(params.paas, agents.radius, h), base_dir);
  check_start(start_key, world, start, agents.radius, 2.0 * h * agents.radius);
  Formable formable(shape, params_for(params.paas, agents.radius, h, width));
  formable.require(agents_key["count"], static_cast<std::size_t>(agents.count));

  const Eigen::Vector3d goal = vec3(doc["goal"]);
  require_free(doc["goal"], world, goal, agents.radius, "the goal");

  std::vector<TimedEvent> events;
  if (doc.has("events"))
    events =
        parse_events(doc["events"], agents.count, formable, time_limit, world, agents.radius, 2.0 * h * agents.radius);

  return Scenario{name,
                  doc.file(),
                  static_cast<std::uint64_t>(seed),
                  time_scale,
                  agents,
                  std::move(start),
                  std::move(shape),
                  h,
                  width,
                  std::move(world),
                  goal,
                  std::move(events),
                  time_limit,
                  std::move(params),
                  disturbance};
}

}  // namespace dg::scenario
