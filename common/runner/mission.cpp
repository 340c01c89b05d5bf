#include "runner/mission.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "map/mapper.hpp"
#include "map/occupancy_map.hpp"
#include "formation/paas_host.hpp"
#include "planner/agent_host.hpp"
#include "runner/meter.hpp"
#include "runner/recording.hpp"
#include "safety/filter.hpp"
#include "util/clock.hpp"
#include "util/parallel.hpp"
#include "util/seed.hpp"

namespace dg::runner {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kMs = 1'000'000;   // ns
constexpr std::int64_t kTick = 10 * kMs;  // metrics sampling, design.md §7
// Ids of the events the runner announces for a silent drone, apart from any scenario's.
constexpr std::uint64_t kLivenessEventIds = 1ull << 62;

using util::to_ns;

// The lockstep period of a rate: a whole number of ticks, or the run cannot keep it.
std::int64_t period_of(double rate_hz, const char* key) {
  const std::int64_t period = to_ns(1.0 / rate_hz);
  if (period < kTick || period % kTick != 0)
    throw std::invalid_argument(std::string("dg-run --inproc: ") + key +
                                " must give a period that is a multiple of 10 ms");
  return period;
}
double to_s(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }  // 8.6e9 ns reads 8.6, not 8.600000000000001

struct Drone {
  int id;
  sim::Vehicle vehicle;
  sim::Lidar lidar;
  std::uint64_t late_state;  // RunOptions::late_replans' stream
  // Between its plans and its vehicle (RunOptions::safety_filter): the mission's guards_'s.
  safety::Guard* guard = nullptr;
  // Whether this cycle's replan is missed: true with probability p (splitmix64's next output).
  bool late(double p) {
    late_state += 0x9E3779B97F4A7C15ull;
    return p > 0.0 && static_cast<double>(util::splitmix64(late_state) >> 11) * 0x1.0p-53 < p;
  }
};

std::optional<safety::GuardSet> guards_for(const std::optional<safety::FilterParams>& filter) {
  if (!filter) return std::nullopt;
  return safety::GuardSet(*filter);
}

class Mission {
 public:
  Mission(const scenario::Scenario& sc, const RunOptions& options)
      : sc_(sc),
        options_(options),
        params_(options.params.value_or(sc.params)),
        scan_period_(period_of(params_.lidar.rate_hz, "lidar.rate_hz")),
        plan_period_(period_of(params_.host.rate_hz, "agent.rate_hz")),
        guide_period_(period_of(params_.guidance_rate_hz, "guidance.rate_hz")),
        map_period_(period_of(params_.map_rate_hz, "map.rate_hz")),
        seed_(options.seed.value_or(sc.seed)),
        flight_(sim::flight(params_.vehicle, params_.level(options.disturbance.value_or(sc.disturbance)),
                            options.vehicle, options.accel_noise)),
        r_plan_(params_.planning_radius(sc.agents.radius, options.disturbance.value_or(sc.disturbance))),
        guards_(guards_for(options.safety_filter ? params_.guard(flight_, sc.agents.radius, sc.agents.a_max)
                                                 : std::nullopt)),
        paas_(sc.shape, sc.formation_params(r_plan_), params_.paas_liveness),
        guidance_(guidance_params()),
        mapper_(map::MapperParams{sc.world.bounds(), params_.map_resolution, params_.map_max_range}),
        recording_(options.out_dir.empty() ? std::nullopt : std::make_optional<Recording>(options.out_dir)),
        meter_(sc.world, sc.agents.radius, sc.goal, recording_ ? &*recording_ : nullptr),
        host_(sc.ids(), agent_params(), params_.host),  // one host of every drone: dg-agent's rules
        pool_(options.threads) {
    if (recording_) {
      recording_->world(sc.world, sc.goal, sc.agents.radius);
      recording_->params(params_);
    }
    if (options.formation == FormationMethod::Laplacian) {
      planner::GlobalPathParams p = params_.global_path;
      p.r_a = r_plan_;
      global_path_.emplace(p, sc.goal);
    }
  }

  metrics::Summary run() {
    const auto wall0 = Clock::now();
    formation::SwarmEvent start{0, formation::SwarmEvent::Kind::Join, {}, sc_.start, scenario::kReasonScenarioStart};
    for (int i = 0; i < sc_.agents.count; ++i) start.agents.push_back(i);
    apply(start, false);
    recompute();
    std::size_t next_event = 0;
    const std::int64_t end = to_ns(sc_.time_limit);
    for (now_ = 0;; now_ += kTick) {
      const std::int64_t now = now_;
      bool changed = false;
      for (; next_event < sc_.events.size() && to_ns(sc_.events[next_event].t) <= now; ++next_event) {
        changed = apply(sc_.events[next_event].event, true) || changed;
      }
      changed = announce_liveness(now) || changed;
      if (changed || paas_.due()) recompute();
      feed_guards(now);
      for (auto& [id, d] : drones_) d.vehicle.advance(now);
      const bool replan = now % plan_period_ == plan_period_ / 2;
      sense_and_guide(now, now % scan_period_ == 0, now % map_period_ == 0, now % guide_period_ == 0, replan);
      if (replan) plan_agents(now);
      const double e_dist = measure(now);
      if (options_.progress && now % 1'000'000'000 == 0)
        options_.progress({to_s(now), sc_.time_limit, static_cast<int>(drones_.size()), e_dist, wall_since(wall0)});
      if (now >= end || meter_.done(sc_.events.size() + 1)) break;
    }

    metrics::Summary s = meter_.summary(sc_.time_limit);
    s.compute = compute_.stats();
    if (guards_) {
      const safety::FilterStats f = guards_->stats();
      s.safety_filter = metrics::FilterSummary{f.calls, f.activations, f.max_correction};
    }
    s.sim_seconds = to_s(now_);
    s.wall_seconds = wall_since(wall0);
    if (recording_) recording_->summary(s);
    return s;
  }

 private:
  guidance::GuidanceParams guidance_params() const {
    guidance::GuidanceParams p = params_.guidance;
    p.deform = options_.deform;
    p.r_agent = r_plan_;
    return p;
  }

  planner::AgentParams agent_params() const {
    planner::AgentParams agent = params_.agent;
    agent.planner.r_a = r_plan_;
    agent.planner.v_max = sc_.agents.v_max;
    agent.planner.a_max = sc_.agents.a_max;
    agent.ground_z = sc_.world.ground_z();
    agent.ceiling_z = sc_.world.bounds().max().z();
    return agent;
  }
  static double wall_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  static double ms_since(Clock::time_point t0) { return 1e3 * wall_since(t0); }

  // Safe on the pool's threads: the statistics do not depend on the order of the samples.
  template <class F>
  auto timed(const char* component, F&& f) {
    const auto t0 = Clock::now();
    auto out = f();
    record(component, ms_since(t0));
    return out;
  }
  void record(const std::string& component, double ms) {
    const std::lock_guard<std::mutex> lock(compute_mutex_);
    compute_.add(component, ms);
  }

  // The event reaches PAAS, the simulator (a joiner hovers at its position, a leaver is gone) and the
  // agents at once. Returns whether the agent set changed.
  bool apply(const formation::SwarmEvent& e, bool starts_recovery) {
    if (!paas_.on_event(e)) {
      meter_.event(to_s(now_), e, starts_recovery);  // listed as refused
      return false;
    }
    for (std::size_t i = 0; i < e.agents.size(); ++i) {
      const int id = e.agents[i];
      if (e.kind == formation::SwarmEvent::Kind::Leave) {
        if (!formation::inferred_leave(e)) {  // else it flies on, unheard
          drones_.erase(id);
          if (guards_) guards_->remove(id);
        }
        continue;
      }
      sim::LidarParams lidar = params_.lidar;
      lidar.seed = util::stream_seed(seed_, id, util::kLidarStream);
      auto [it, fresh] =
          drones_.emplace(id, Drone{id, sim::make_vehicle(flight_, seed_, id, e.positions[i], now_), sim::Lidar(lidar),
                                    util::stream_seed(seed_, id, util::kLateStream), nullptr});
      if (fresh && guards_) {
        it->second.guard = &guards_->add(id);
        it->second.vehicle.set_guard(it->second.guard);
      }
      paas_.on_heard(id);  // its vehicle is made: no phantom (between processes, its first plan says so)
    }
    host_.on_event(e, now_);
    meter_.event(to_s(now_), e, starts_recovery);
    return true;
  }

  // Every guard hears the others' odometry, as a drone would over the link: their estimates,
  // measured the level's delay ago.
  void feed_guards(std::int64_t now) {
    if (!guards_) return;
    const std::int64_t stamp = now - to_ns(flight_.disturbance.delay);
    for (const auto& [id, d] : drones_) {
      const sim::VehicleState x = d.vehicle.estimate();
      guards_->on_odometry(id, {x.p, x.v}, stamp);
    }
  }

  // As dg-paas: the slots placed on the DVS where it is now, or on the swarm before there is one.
  void recompute() {
    if (const formation::Assignment* a = timed("paas", [&] { return paas_.step(now_); })) {
      meter_.assignment(to_s(now_), *a);
      host_.on_assignment(*a);
    }
  }

  // As dg-paas: a drone whose planner fell silent leaves the formation (it may still fly), and
  // joins again when it plans again.
  bool announce_liveness(std::int64_t now) {
    bool changed = false;
    for (formation::SwarmEvent e : paas_.liveness(now)) {
      spdlog::warn("t = {:.2f} s: {} agent(s) from {}: {}, they {} the formation", to_s(now), e.agents.size(),
                   e.agents.front(), e.reason, e.kind == formation::SwarmEvent::Kind::Leave ? "leave" : "join");
      e.id = kLivenessEventIds + liveness_events_++;
      changed = apply(e, true) || changed;
    }
    return changed;
  }

  // Side by side on the pool: the drones' scans (each has its own LiDAR and map) and the swarm
  // map's publication, which thus holds the clouds up to the scans before. Then, again side by
  // side, the swarm map takes the new forwarded clouds in id order, as one dg-mapper would, while
  // the guidance plans on the map just published (a decoded copy, which the inserts do not touch);
  // when the agents replan next, the inserts go beside their replans instead. Nothing depends on
  // the threads.
  void sense_and_guide(std::int64_t now, bool scan, bool publish, bool guide, bool replan_next) {
    std::vector<std::function<void()>> tasks;
    std::shared_ptr<const map::OccupancyMap> published;
    if (publish && mapper_.insertions() > 0)
      tasks.emplace_back([&] {
        // Through the bytes dg-mapper publishes, so dg-guidance's decoder is what the runner plans on.
        published = timed("map_publish", [&] {
          return std::make_shared<const map::OccupancyMap>(
              map::OccupancyMap::decode(mapper_.serialize(), sc_.world.bounds(), params_.map_resolution));
        });
      });
    // Each scan reaches its drone's host at once, as if dg-agent replanned on every scan. The
    // odometry goes in first, one drone after another: a drone's first odometry re-indexes the
    // swarm, which the hosts share.
    const std::vector<Drone*> drones = scan ? drone_list() : std::vector<Drone*>{};
    for (Drone* d : drones) {
      const sim::VehicleState x = d->vehicle.estimate();
      host_.on_odometry(d->id, {x.p, x.v, x.a}, now);
    }
    clouds_.assign(drones.size(), {});
    for (std::size_t k = 0; k < drones.size(); ++k)
      tasks.emplace_back([&, k] {
        Drone& d = *drones[k];
        auto points = timed("lidar", [&] { return sim::registered_scan(d.lidar, sc_.world, d.vehicle); });
        if (d.guard) d.guard->on_scan(points.origin, points.points);
        host_.on_scan(d.id, {points.origin, std::move(points.points)});
        clouds_[k] = timed("local_map", [&] { return host_.sense(d.id, now); });
      });
    pool_.run(tasks);
    if (published) {
      map_ = std::move(published);
      if (recording_) recording_->map(to_s(now), *map_);
    }
    if (!guide && (replan_next || clouds_.empty())) return;
    tasks = {[this] { insert_clouds(); }};
    if (guide)
      tasks.emplace_back([&] {
        if (global_path_)
          update_global_path(now);
        else
          plan_dvs(now);
      });
    pool_.run(tasks);
  }

  void insert_clouds() {
    for (const auto& drone : clouds_)
      for (const map::Cloud& cloud : drone) timed("mapper", [&] { return mapper_.insert(cloud.origin, cloud.points); });
    clouds_.clear();
  }

  // Where every drone will be at t_ns: on its plan, or where its odometry says it is before it has one.
  std::map<int, Eigen::Vector3d> positions_at(std::int64_t t_ns) const {
    std::map<int, Eigen::Vector3d> positions;
    for (const auto& [id, d] : drones_) {
      const auto t = host_.published().find(id);
      positions[id] = t == host_.published().end() ? d.vehicle.estimate().p
                                                   : Eigen::Vector3d(t->second.position(t->second.local_time(t_ns)));
    }
    return positions;
  }

  void plan_dvs(std::int64_t now) {
    const auto& assignment = paas_.paas()->assignment();
    if (!assignment) return;
    const std::int64_t start_ns = now + to_ns(params_.guidance_lead_s);
    const std::map<int, Eigen::Vector3d> positions = positions_at(start_ns);
    const auto head = guidance::plan_start(dvs_ ? &*dvs_ : nullptr, *assignment, positions, start_ns);
    if (!head) return;
    std::optional<guidance::MapEnvironment> env;
    if (map_) env.emplace(*map_);
    guidance::GuidanceInput input;
    input.start_ns = start_ns;
    input.state = *head;
    input.assignment = &*assignment;
    input.goal = sc_.goal;
    input.v_max = sc_.agents.v_max;
    input.a_max = sc_.agents.a_max;
    input.env = env ? &*env : nullptr;
    input.positions = &positions;
    const auto plan = timed("guidance", [&] { return guidance_.plan(input); });
    if (plan.status != guidance::PlanStatus::Ok && plan.reason != last_hold_)
      spdlog::warn("t = {:.2f} s: guidance holds: {}", to_s(now), plan.reason);
    last_hold_ = plan.status == guidance::PlanStatus::Ok ? "" : plan.reason;
    if (plan.trajectory.empty()) return;
    dvs_ = plan.trajectory;
    host_.on_dvs(plan.trajectory, now);
    paas_.on_dvs(plan.trajectory);
  }

  // The SF baseline's stand-in for the guidance, at its rate and on the same map: the global path
  // from the formation's centre as it will be when the agents' next plans start.
  void update_global_path(std::int64_t now) {
    if (drones_.empty()) return;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& [id, p] : positions_at(now + to_ns(params_.host.lead_s) + plan_period_ / 2)) centre += p;
    centre /= static_cast<double>(drones_.size());
    // Aliasing: the field is the map's member, and the path keeps the whole map alive through it.
    std::shared_ptr<const map::DistanceField> field =
        map_ ? std::shared_ptr<const map::DistanceField>(map_, &map_->field()) : nullptr;
    const auto status = timed("global_path", [&] { return global_path_->update(std::move(field), centre); });
    if (status == planner::GlobalPath::Update::NoPath && !path_lost_)
      spdlog::warn("t = {:.2f} s: no global path to the goal on the swarm map, the last one stays", to_s(now));
    path_lost_ = status == planner::GlobalPath::Update::NoPath;
  }

  // One after the other, each against the latest plans of all the others, in the order of the
  // host's queue: agents on a network replan at different instants (two at the very same one is a
  // race that only dg-launch shows). [decision] Not side by side against the cycle before's plans:
  // measured with `dg-bench missions`, that was 2x faster on 2 cores but the agents, planning
  // against plans 0.2 s old, recovered slower (heart20 +4: 10.8 s against 6.6 s) and once collided.
  // The EDTs, which need no plan, are computed on the other threads meanwhile, in id order, and a
  // replan waits only for its own drone's.
  void plan_agents(std::int64_t now) {
    const std::vector<Drone*> drones = drone_list();
    std::map<int, std::size_t> index;
    std::set<int> late;
    for (std::size_t k = 0; k < drones.size(); ++k) {
      Drone& d = *drones[k];
      index[d.id] = k;
      const sim::VehicleState x = d.vehicle.estimate();
      host_.on_odometry(d.id, {x.p, x.v, x.a}, now);
      if (d.late(options_.late_replans)) late.insert(d.id);
    }
    host_.start_cycle(late);
    std::mutex mutex;
    std::condition_variable edt_done;
    std::vector<char> ready(drones.size(), 0);
    std::atomic<std::size_t> next_edt{0};
    const auto edts = [&] {
      for (std::size_t k; (k = next_edt++) < drones.size();) {
        timed("edt", [&] { return &host_.agent(drones[k]->id).local_map().field(); });  // apart from the replan
        const std::lock_guard<std::mutex> lock(mutex);
        ready[k] = 1;
        edt_done.notify_all();
      }
    };
    const auto replans = [&] {
      while (const std::optional<int> id = host_.next(now)) {
        Drone& d = *drones[index.at(*id)];
        {
          std::unique_lock<std::mutex> lock(mutex);
          edt_done.wait(lock, [&] { return ready[index.at(*id)] != 0; });
        }
        adopt(now, d, global_path_ ? host_.replan_to_goal(*id, now, *global_path_) : host_.replan(*id, now));
      }
    };
    // The EDT tasks come first: on one thread they all run before the replans, which wait for them.
    // The swarm map's inserts, if the scans left any, take the first thread the EDTs free.
    std::vector<std::function<void()>> tasks(std::size_t(std::max(1, pool_.threads() - 1)), edts);
    tasks.emplace_back(replans);
    tasks.emplace_back([this] { insert_clouds(); });
    pool_.run(tasks);
  }

  void adopt(std::int64_t now, Drone& d, const planner::Replan& replan) {
    const planner::PlanResult& result = replan.result;
    record("agent", result.solve_ms);
    if (options_.replanned) options_.replanned(result);
    if (result.status != planner::PlanStatus::Ok)
      spdlog::debug(
          "t = {:.2f} s: agent {}: {} (candidate: {}, obstacle {:.2f} m, agents {:.2f} m, speed {:.2f}, "
          "accel {:.2f})",
          to_s(now), d.id, planner::to_string(result.status), result.solved ? "rejected" : "none",
          result.candidate.obstacle, result.candidate.agents, result.candidate.speed, result.candidate.accel);
    d.vehicle.set_plan(result.trajectory);
    paas_.on_trajectory(d.id, result.trajectory);
  }

  std::vector<Drone*> drone_list() {
    std::vector<Drone*> out;
    for (auto& [id, d] : drones_) out.push_back(&d);
    return out;
  }

  // One 10 ms sample of design.md §7 on the true states; returns e_dist against the current assignment.
  double measure(std::int64_t now) {
    std::map<int, DroneState> states;
    for (const auto& [id, d] : drones_) states[id] = {d.vehicle.state().p, d.vehicle.state().v};
    return meter_.sample(to_s(now), states, dvs_ ? std::optional(formation::dvs_at(*dvs_, now)) : std::nullopt);
  }

  const scenario::Scenario& sc_;
  const RunOptions& options_;
  const params::Params params_;
  const std::int64_t scan_period_, plan_period_, guide_period_, map_period_;  // ns
  std::uint64_t seed_;
  const sim::Flight flight_;                // every drone's, seeded per drone
  const double r_plan_;                     // m, every planner's r_a; the meter's is the drone's
  std::optional<safety::GuardSet> guards_;  // none: no guard flies
  formation::PaasHost paas_;
  std::uint64_t liveness_events_ = 0;
  guidance::Guidance guidance_;
  map::Mapper mapper_;
  std::shared_ptr<const map::OccupancyMap> map_;
  std::vector<std::vector<map::Cloud>> clouds_;  // from the last scans, for the swarm map
  std::map<int, Drone> drones_;
  std::optional<traj::Trajectory> dvs_;
  std::string last_hold_;
  std::optional<planner::GlobalPath> global_path_;  // Laplacian only
  bool path_lost_ = false;                          // the last update found no path
  std::int64_t now_ = 0;                            // mission clock, ns
  std::optional<Recording> recording_;
  MissionMeter meter_;
  planner::AgentHost host_;
  metrics::ComputeRecorder compute_;
  std::mutex compute_mutex_;
  util::WorkerPool pool_;
};

}  // namespace

metrics::Summary run_mission(const scenario::Scenario& scenario, const RunOptions& options) {
  if (!(options.late_replans >= 0.0 && options.late_replans < 1.0))
    throw std::invalid_argument("RunOptions: late_replans must be in [0, 1)");
  return Mission(scenario, options).run();
}

}  // namespace dg::runner
