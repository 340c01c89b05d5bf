#include "params/params.hpp"

#include <CLI/CLI.hpp>

#include <charconv>
#include <set>
#include <type_traits>

#include "util/yaml.hpp"

namespace dg::params {

extern const char* const kDefaultYaml;  // deploy/params/default.yaml, generated at build time

namespace {

enum class Range { any, positive, non_negative, unit };

// Each struct's keys, once: the reader and the writer walk the same list.
template <class V>
void fields(V& v, traj::LbfgsParams& p) {
  v("memory", p.memory, Range::positive);
  v("g_epsilon", p.g_epsilon, Range::non_negative);
  v("past", p.past, Range::non_negative);
  v("delta", p.delta, Range::non_negative);
  v("max_iterations", p.max_iterations, Range::positive);
  v("max_linesearch", p.max_linesearch, Range::positive);
  v("c1", p.c1, Range::positive);
  v("c2", p.c2, Range::positive);
  v("cautious", p.cautious, Range::non_negative);
  v("cost_noise", p.cost_noise, Range::non_negative);
  v("min_step", p.min_step, Range::positive);
  v("max_step", p.max_step, Range::positive);
}

template <class V>
void fields(V& v, formation::LloydParams& p) {
  v("samples_per_agent", p.samples_per_agent, Range::positive);
  v("min_samples", p.min_samples, Range::positive);
  v("tolerance", p.tolerance, Range::non_negative);
  v("max_iterations", p.max_iterations, Range::positive);
}

template <class V>
void fields(V& v, formation::FormationParams& p) {
  v("r0", p.r0, Range::positive);
  v.nest("lloyd", p.lloyd);
}

template <class V>
void fields(V& v, guidance::SearchParams& p) {
  v("yaw_deg", p.yaw_deg, Range::any);
  v("pitch_deg", p.pitch_deg, Range::any);
  v("scales", p.scales, Range::positive);
  v("alphas", p.alphas, Range::positive);
  v("horizon", p.horizon, Range::positive);
  v("horizon_per_r", p.horizon_per_r, Range::non_negative);
  v("step", p.step, Range::positive);
  v("w_d", p.w_d, Range::non_negative);
  v("w_o", p.w_o, Range::non_negative);
  v("w_e", p.w_e, Range::non_negative);
  v("hysteresis", p.hysteresis, Range::non_negative);
  v("hysteresis_floor", p.hysteresis_floor, Range::non_negative);
  v("clearance_slack", p.clearance_slack, Range::non_negative);
  v("spacing_slack", p.spacing_slack, Range::non_negative);
  v("sidestep", p.sidestep, Range::non_negative);
  v("max_sidestep_fraction", p.max_sidestep_fraction, Range::non_negative);
  v("sidestep_spacing", p.sidestep_spacing, Range::non_negative);
  v("sidestep_sample", p.sidestep_sample, Range::positive);
}

template <class V>
void fields(V& v, guidance::OptimizerParams& p) {
  v("w_energy", p.w_energy, Range::non_negative);
  v("w_time", p.w_time, Range::non_negative);
  v("samples_per_piece", p.samples_per_piece, Range::positive);
  v("w_dynamics", p.w_dynamics, Range::non_negative);
  v("w_bounds", p.w_bounds, Range::non_negative);
  v("w_spacing", p.w_spacing, Range::non_negative);
  v("w_clearance", p.w_clearance, Range::non_negative);
  v("w_shape", p.w_shape, Range::non_negative);
  v.nest("lbfgs", p.lbfgs);
}

template <class V>
void fields(V& v, guidance::GuidanceParams& p) {
  v("margin", p.margin, Range::non_negative);
  v("graze_slack", p.graze_slack, Range::non_negative);
  v("optimizer_slack", p.optimizer_slack, Range::non_negative);
  v("spacing_slack", p.spacing_slack, Range::non_negative);
  v("speed_slack", p.speed_slack, Range::non_negative);
  v("piece_length", p.piece_length, Range::positive);
  v("check_dt", p.check_dt, Range::positive);
  v("wait_lag", p.wait_lag, Range::non_negative);
  v("wait_span", p.wait_span, Range::positive);
  v("wait_floor", p.wait_floor, Range::positive);
  v("launch_gain", p.launch_gain, Range::positive);
  v("launch_fade", p.launch_fade, Range::positive);
  v.nest("search", p.search);
  v.nest("optimizer", p.optimizer);
}

template <class V>
void fields(V& v, planner::PlannerParams& p) {
  v("horizon", p.horizon, Range::positive);
  v("pieces", p.pieces, Range::positive);
  v("samples_per_piece", p.samples_per_piece, Range::positive);
  v("rho", p.rho, Range::non_negative);
  v("formation_scale", p.formation_scale, Range::positive);
  v("w_formation", p.w_formation, Range::non_negative);
  v("w_obstacle", p.w_obstacle, Range::non_negative);
  v("w_swarm", p.w_swarm, Range::non_negative);
  v("w_v", p.w_v, Range::non_negative);
  v("w_a", p.w_a, Range::non_negative);
  v("obstacle_margin", p.obstacle_margin, Range::non_negative);
  v("swarm_margin", p.swarm_margin, Range::non_negative);
  v("downwash", p.downwash, Range::positive);
  v("check_dt", p.check_dt, Range::positive);
  v("check_window", p.check_window, Range::positive);
  v("limit_tolerance", p.limit_tolerance, Range::positive);
  v("keep_margin", p.keep_margin, Range::non_negative);
  v("detours", p.detours, Range::any);
  v("stop_offsets", p.stop_offsets, Range::any);
  v("gentle_brakes", p.gentle_brakes, Range::positive);
  v.nest("lbfgs", p.lbfgs);
}

template <class V>
void fields(V& v, map::LocalMapParams& p) {
  v("size", p.size, Range::positive);
  v("resolution", p.resolution, Range::positive);
  v("max_distance", p.max_distance, Range::positive);
  v("unknown_margin", p.unknown_margin, Range::non_negative);
  v("hit", p.hit, Range::positive);
  v("miss", p.miss, Range::any);
  v("clamp_min", p.clamp_min, Range::any);
  v("clamp_max", p.clamp_max, Range::positive);
}

template <class V>
void fields(V& v, map::FovParams& p) {
  v("fov_deg", p.fov_deg, Range::positive);
  v("horizon", p.horizon, Range::positive);
  v("voxel", p.voxel, Range::positive);
  v("max_points", p.max_points, Range::positive);
}

template <class V>
void fields(V& v, planner::HostParams& p) {
  v("rate_hz", p.rate_hz, Range::positive);
  v("lead_s", p.lead_s, Range::non_negative);
  v("dvs_timeout_s", p.dvs_timeout_s, Range::positive);
  v("vehicle_timeout_s", p.vehicle_timeout_s, Range::positive);
  v("max_pending_scans", p.max_pending_scans, Range::positive);
  v("unheard_restart_s", p.unheard_restart_s, Range::positive);
  v("silent_start_s", p.silent_start_s, Range::positive);
}

template <class V>
void fields(V& v, planner::AgentParams& p, planner::HostParams& host, double& margin_between_processes) {
  fields(v, host);
  v("swarm_margin_between_processes", margin_between_processes, Range::non_negative);
  v("w_laplacian", p.w_laplacian, Range::non_negative);
  v.nest("planner", p.planner);
  v.nest("local_map", p.map);
  v.nest("forward", p.fov);
}

template <class V>
void fields(V& v, planner::GlobalPathParams& p) {
  v("margin", p.margin, Range::non_negative);
  v("lookahead", p.lookahead, Range::positive);
}

template <class V>
void fields(V& v, sim::LidarParams& p) {
  v("rays", p.rays, Range::positive);
  v("rate_hz", p.rate_hz, Range::positive);
  v("min_range", p.min_range, Range::non_negative);
  v("max_range", p.max_range, Range::positive);
  v("elevation_min_deg", p.elevation_min_deg, Range::any);
  v("elevation_max_deg", p.elevation_max_deg, Range::any);
  v("range_noise", p.range_noise, Range::non_negative);
}

template <class V>
void fields(V& v, sim::VehicleParams& p) {
  v("omega", p.omega, Range::positive);
  v("zeta", p.zeta, Range::positive);
  v("lag", p.lag, Range::non_negative);
  v("step", p.step, Range::positive);
}

template <class V>
void fields(V& v, safety::Sizing& p) {
  v("sigmas", p.sigmas, Range::non_negative);
  v("gamma", p.gamma, Range::positive);
  v("brake_fraction", p.brake_fraction, Range::positive);
  v("range", p.range, Range::positive);
  v("max_points", p.max_points, Range::non_negative);
}

template <class V>
void fields(V& v, sim::WindParams& p) {
  v("sigma", p.sigma, Range::non_negative);
  v("tau", p.tau, Range::non_negative);
  v("shared", p.shared, Range::unit);
}

template <class V>
void fields(V& v, sim::LocalisationParams& p) {
  v("position_noise", p.position_noise, Range::non_negative);
  v("velocity_noise", p.velocity_noise, Range::non_negative);
  v("drift", p.drift, Range::non_negative);
  v("drift_tau", p.drift_tau, Range::non_negative);
}

template <class V>
void fields(V& v, sim::LevelParams& p) {
  v("vehicle", p.model, Range::any);
  v("accel_noise", p.accel_noise, Range::non_negative);
  v.nest("wind", p.disturbance.wind);
  v.nest("localisation", p.disturbance.localisation);
  v("delay", p.disturbance.delay, Range::non_negative);
  v("margin", p.margin, Range::non_negative);
}

template <class V>
void fields(V& v, px4::BridgeParams& p) {
  v("warmup_s", p.warmup_s, Range::positive);
  v("command_retry_s", p.command_retry_s, Range::positive);
  v("plan_timeout_s", p.plan_timeout_s, Range::positive);
  v("status_timeout_s", p.status_timeout_s, Range::positive);
  v("clock_window_s", p.clock_window_s, Range::positive);
}

template <class V>
void fields(V& v, px4::AutopilotParams& p) {
  v("heartbeat_window_s", p.heartbeat_window_s, Range::positive);
  v("heartbeat_min_hz", p.heartbeat_min_hz, Range::positive);
  v("offboard_loss_s", p.offboard_loss_s, Range::positive);
  v("setpoint_span_s", p.setpoint_span_s, Range::positive);
  v("land_speed", p.land_speed, Range::positive);
}

// The file's sections. A section with several structs lists their keys side by side.
template <class V>
void fields(V& v, Params& p) {
  v.section("paas", [&](V& s) {
    s("silent_s", p.paas_liveness.silent_s, Range::positive);
    s("unheard_s", p.paas_liveness.unheard_s, Range::positive);
    s("admit_s", p.paas_liveness.admit_s, Range::positive);
    fields(s, p.paas);
  });
  v.section("guidance", [&](V& s) {
    s("rate_hz", p.guidance_rate_hz, Range::positive);
    s("lead_s", p.guidance_lead_s, Range::non_negative);
    s("unheard_restart_s", p.guidance_unheard_restart_s, Range::positive);
    fields(s, p.guidance);
  });
  v.section("agent", [&](V& s) { fields(s, p.agent, p.host, p.swarm_margin_between_processes); });
  v.nest("global_path", p.global_path);
  v.section("map", [&](V& s) {
    s("resolution", p.map_resolution, Range::positive);
    s("max_range", p.map_max_range, Range::positive);
    s("rate_hz", p.map_rate_hz, Range::positive);
  });
  v.nest("lidar", p.lidar);
  v.nest("vehicle", p.vehicle);
  v.nest("safety", p.safety);
  v.section("disturbance", [&](V& s) {
    for (const sim::Level l : sim::kLevels) s.nest(sim::to_string(l), p.disturbance[static_cast<std::size_t>(l)]);
  });
  v.section("px4", [&](V& s) {
    s.nest("bridge", p.px4_bridge);
    s.nest("autopilot", p.px4_autopilot);
  });
}

bool in_range(double x, Range r) {
  switch (r) {
    case Range::positive:
      return x > 0.0;
    case Range::non_negative:
      return x >= 0.0;
    case Range::unit:
      return x >= 0.0 && x <= 1.0;
    case Range::any:
      break;
  }
  return true;
}

const char* range_text(Range r) { return r == Range::positive ? "> 0" : r == Range::unit ? "in [0, 1]" : ">= 0"; }

// Applies the keys a document holds; every key of the document must be one of the list, and with
// `complete` (the shipped file) every key of the list must be in the document.
class Reader {
 public:
  Reader(const util::Yaml& node, bool complete) : node_(node), complete_(complete) {
    if (!node_.is_map()) node_.fail("expected a map of parameters");
  }

  template <class T>
  void operator()(const char* key, T& field, Range range) {
    if (!present(key)) return;
    const util::Yaml n = node_[key];
    read(n, field);
    check(n, field, range);
  }
  template <class S>
  void nest(const char* key, S& s) {
    section(key, [&](Reader& r) {
      fields(r, s);
      r.validate(s);
    });
  }
  template <class F>
  void section(const char* key, F&& f) {
    if (!present(key)) return;
    Reader r(node_[key], complete_);
    f(r);
    r.no_other_keys();
  }
  void no_other_keys() const {
    for (const std::string& k : node_.keys())
      if (!seen_.count(k)) {
        std::string known;
        for (const std::string& s : seen_) known += (known.empty() ? "" : ", ") + s;
        node_.fail("unknown key '" + k + "' (known here: " + known + ")");
      }
  }

 private:
  bool present(const char* key) {
    seen_.insert(key);
    if (node_.has(key)) return true;
    if (complete_) node_.fail(std::string("missing key '") + key + "': every key needs a shipped value");
    return false;
  }

  static void read(const util::Yaml& n, double& x) { x = n.as<double>(); }
  static void read(const util::Yaml& n, float& x) { x = static_cast<float>(n.as<double>()); }
  static void read(const util::Yaml& n, int& x) { x = n.as<int>(); }
  static void read(const util::Yaml& n, std::size_t& x) {
    const int v = n.as<int>();
    if (v < 0) n.fail("expected a count >= 0");
    x = static_cast<std::size_t>(v);
  }
  static void read(const util::Yaml& n, std::vector<double>& x) { x = n.as<std::vector<double>>(); }
  static void read(const util::Yaml& n, sim::VehicleParams::Model& x) {
    const auto m = sim::parse_model(n.as<std::string>());
    if (!m) n.fail("expected ideal or second-order");
    x = *m;
  }
  template <int N>
  static void read(const util::Yaml& n, Eigen::Matrix<double, N, 1>& x) {
    const std::vector<double> v = n.as<std::vector<double>>();
    if (v.size() != static_cast<std::size_t>(N)) n.fail("expected a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i) x(i) = v[static_cast<std::size_t>(i)];
  }

  template <class T>
  static void check(const util::Yaml& n, const T& x, Range r) {
    if (!in_range(static_cast<double>(x), r)) n.fail(std::string("must be ") + range_text(r));
  }
  static void check(const util::Yaml&, sim::VehicleParams::Model, Range) {}
  static void check(const util::Yaml& n, const std::vector<double>& x, Range r) {
    if (x.empty()) n.fail("expected a non-empty list");
    for (double v : x)
      if (!in_range(v, r)) n.fail(std::string("every entry must be ") + range_text(r));
  }
  template <int N>
  static void check(const util::Yaml& n, const Eigen::Matrix<double, N, 1>& x, Range r) {
    for (int i = 0; i < N; ++i)
      if (!in_range(x(i), r)) n.fail(std::string("every entry must be ") + range_text(r));
  }

  // What one key's range cannot say: a structure whose keys only make sense together.
  template <class S>
  void validate(const S&) const {}
  void validate(const px4::BridgeParams& p) const {
    if (const std::string why = px4::problem(p); !why.empty()) node_.fail(why);
  }
  void validate(const px4::AutopilotParams& p) const {
    if (const std::string why = px4::problem(p); !why.empty()) node_.fail(why);
  }
  void validate(const sim::LevelParams& p) const {
    // A level given in part is checked whole: its other keys are the base's, read before.
    if (const std::string why = sim::problem(p.disturbance); !why.empty()) node_.fail(why);
  }

  util::Yaml node_;
  bool complete_;
  std::set<std::string> seen_;
};

class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : out_(out) {}

  template <class T>
  void operator()(const char* key, const T& field, Range) {
    out_ << YAML::Key << key << YAML::Value;
    write(field);
  }
  template <class S>
  void nest(const char* key, S& s) {
    section(key, [&](Writer& w) { fields(w, s); });
  }
  template <class F>
  void section(const char* key, F&& f) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    f(*this);
    out_ << YAML::EndMap;
  }

 private:
  // The shortest text that reads back as the same number: 0.2, not 0.20000000000000001.
  template <class F, std::enable_if_t<std::is_floating_point_v<F>, int> = 0>
  void write(F x) {
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
    out_ << std::string(buf, end);
  }
  void write(int x) { out_ << x; }
  void write(sim::VehicleParams::Model x) { out_ << sim::to_string(x); }
  void write(std::size_t x) { out_ << x; }
  void write(const std::vector<double>& x) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (double v : x) write(v);
    out_ << YAML::EndSeq;
  }
  template <int N>
  void write(const Eigen::Matrix<double, N, 1>& x) {
    write(std::vector<double>(x.data(), x.data() + N));
  }

  YAML::Emitter& out_;
};

// Every key of the list from the shipped file: a value it forgot would fly as zero.
Params read(const util::Yaml& doc, Params p, bool complete) {
  if (doc.node().IsNull() && !complete) return p;
  Reader r(doc, complete);
  fields(r, p);
  r.no_other_keys();
  return p;
}

}  // namespace

const Params& defaults() {
  static const Params p = read(util::Yaml::parse(kDefaultYaml, "deploy/params/default.yaml"), Params{}, true);
  return p;
}

// A copy, returned only whole: a file is applied entirely or not at all.
Params apply(const Params& base, const util::Yaml& doc) { return read(doc, base, false); }

Params load(const Params& base, const std::string& file) {
  return file.empty() ? base : apply(base, util::Yaml::load_file(file));
}

void add_disturbance_option(CLI::App& app, std::optional<sim::Level>& level, const std::string& default_text) {
  std::vector<std::string> names;
  for (const sim::Level l : sim::kLevels) names.emplace_back(sim::to_string(l));
  app.add_option_function<std::string>(
         "--disturbance", [&level](const std::string& name) { level = sim::parse_level(name); },
         "tracking, wind, localisation error and odometry delay of the simulated drones: one of the parameter "
         "file's disturbance levels (default: " +
             default_text + ")")
      ->check(CLI::IsMember(names));
}

std::string to_yaml(const Params& params) {
  Params p = params;
  YAML::Emitter out;
  out << YAML::BeginMap;
  Writer w(out);
  fields(w, p);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::optional<safety::FilterParams> Params::guard(const sim::Flight& flight, double r_a, double a_max) const {
  if (flight.vehicle.model != sim::VehicleParams::Model::SecondOrder) return std::nullopt;
  return safety::size_filter(safety, r_a, a_max, sim::position_sigma(flight.disturbance),
                             flight.disturbance.wind.sigma);
}

}  // namespace dg::params
