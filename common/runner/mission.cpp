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

#include "formation/outline.hpp"
#include "map/mapper.hpp"
#include "map/occupancy_map.hpp"
#include "planner/replan_queue.hpp"
#include "runner/meter.hpp"
#include "runner/recording.hpp"
#include "util/parallel.hpp"
#include "util/seed.hpp"

namespace dg::runner {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr std::int64_t kTick = 10 * kMs;  // metrics sampling, DESIGN §8
constexpr std::int64_t kScanPeriod = 100 * kMs, kPlanPeriod = 200 * kMs, kMapPeriod = 500 * kMs;

std::int64_t to_ns(double s) { return std::llround(1e9 * s); }
double to_s(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }  // 8.6e9 ns reads 8.6, not 8.600000000000001

struct Drone {
  sim::Vehicle vehicle;
  sim::Lidar lidar;
  planner::Agent agent;
  std::uint64_t late_state;  // RunOptions::late_replans' stream
  // Whether this cycle's replan is missed: true with probability p (splitmix64's next output).
  bool late(double p) {
    late_state += 0x9E3779B97F4A7C15ull;
    return p > 0.0 && static_cast<double>(util::splitmix64(late_state) >> 11) * 0x1.0p-53 < p;
  }
};

class Mission {
 public:
  Mission(const scenario::Scenario& sc, const RunOptions& options)
      : sc_(sc),
        options_(options),
        seed_(options.seed.value_or(sc.seed)),
        paas_(sc.shape, sc.formation_params()),
        guidance_(guidance_params()),
        mapper_(map::MapperParams{sc.world.bounds(), options.map_resolution}),
        recording_(options.out_dir.empty() ? std::nullopt : std::make_optional<Recording>(options.out_dir)),
        meter_(sc.world, sc.agents.radius, sc.goal, recording_ ? &*recording_ : nullptr),
        pool_(options.threads) {
    if (recording_) recording_->world(sc.world, sc.goal, sc.agents.radius);
    if (options.formation == FormationMethod::Laplacian) {
      planner::GlobalPathParams p = options.global_path;
      p.r_a = sc.agents.radius;
      global_path_.emplace(p, sc.goal);
    }
  }

  metrics::Summary run() {
    const auto wall0 = Clock::now();
    formation::SwarmEvent start{0, formation::SwarmEvent::Kind::Join, {}, sc_.start};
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
      if (changed) recompute();
      for (auto& [id, d] : drones_) d.vehicle.advance(now);
      const bool replan = now % kPlanPeriod == kPlanPeriod / 2;
      sense_and_guide(now, now % kScanPeriod == 0, now % kMapPeriod == 0, now % kPlanPeriod == 0, replan);
      if (replan) plan_agents(now);
      const double e_dist = measure(now);
      if (options_.progress && now % 1'000'000'000 == 0)
        options_.progress({to_s(now), sc_.time_limit, static_cast<int>(drones_.size()), e_dist, wall_since(wall0)});
      if (now >= end || (next_event == sc_.events.size() && meter_.done())) break;
    }

    metrics::Summary s = meter_.summary(sc_.time_limit);
    s.compute = compute_.stats();
    s.sim_seconds = to_s(now_);
    s.wall_seconds = wall_since(wall0);
    if (recording_) recording_->summary(s);
    return s;
  }

 private:
  guidance::GuidanceParams guidance_params() const {
    guidance::GuidanceParams p = options_.guidance;
    p.r_agent = sc_.agents.radius;
    return p;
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
    const int before = static_cast<int>(drones_.size());
    if (!paas_.apply(e)) return false;
    for (std::size_t i = 0; i < e.agents.size(); ++i) {
      const int id = e.agents[i];
      if (e.kind == formation::SwarmEvent::Kind::Leave) {
        drones_.erase(id);
        trajectories_.erase(id);
        continue;
      }
      sim::VehicleParams vehicle = options_.vehicle;
      vehicle.seed = util::stream_seed(seed_, id, util::kVehicleStream);
      sim::LidarParams lidar = options_.lidar;
      lidar.seed = util::stream_seed(seed_, id, util::kLidarStream);
      planner::AgentParams agent = options_.agent;
      agent.planner.r_a = sc_.agents.radius;
      agent.planner.v_max = sc_.agents.v_max;
      agent.planner.a_max = sc_.agents.a_max;
      agent.ground_z = sc_.world.ground_z();
      drones_.emplace(id, Drone{sim::Vehicle(e.positions[i], now_, vehicle), sim::Lidar(lidar), planner::Agent(id, agent),
                                util::stream_seed(seed_, id, util::kLateStream)});
    }
    meter_.event(to_s(now_), e, before, static_cast<int>(drones_.size()), starts_recovery);
    return true;
  }

  // As dg-paas: the slots placed on the DVS where it is now, or on the swarm before there is one.
  void recompute() {
    std::map<int, Eigen::Vector3d> positions;
    for (const auto& [id, d] : drones_) positions[id] = d.vehicle.state().p;
    std::optional<formation::DvsState> state;
    if (dvs_) {
      const Eigen::VectorXd s = dvs_->position(dvs_->local_time(now_));
      state = formation::DvsState{s.head<3>(), std::nullopt, s(4)};
    }
    try {
      timed("paas", [&] { return &paas_.recompute(positions, state); });
      meter_.assignment(to_s(now_), *paas_.assignment());
    } catch (const formation::FormationError& e) {
      spdlog::error("no new assignment, the last one stays: {}", e.what());
    }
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
              map::OccupancyMap::decode(mapper_.serialize(), sc_.world.bounds(), options_.map_resolution));
        });
      });
    const std::vector<Drone*> drones = scan ? drone_list() : std::vector<Drone*>{};
    clouds_.assign(drones.size(), std::nullopt);
    const auto& a = paas_.assignment();
    const std::set<int> outline = a && scan ? formation::outline_agents(*a) : std::set<int>{};
    for (std::size_t k = 0; k < drones.size(); ++k)
      tasks.emplace_back([&, k] {
        Drone& d = *drones[k];
        const sim::VehicleState& x = d.vehicle.state();
        const auto points = timed("lidar", [&] { return d.lidar.scan(sc_.world, x.p, Eigen::Quaterniond::Identity()); });
        clouds_[k] = timed("local_map", [&] {
          return d.agent.sense(now, points.origin, points.points, x.v, outline.count(d.agent.id()) > 0);
        });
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
    for (const auto& cloud : clouds_)
      if (cloud) timed("mapper", [&] { return mapper_.insert(cloud->origin, cloud->points); });
    clouds_.clear();
  }

  // Where every drone will be at t_ns: on its plan, or where it is before it has one.
  std::map<int, Eigen::Vector3d> positions_at(std::int64_t t_ns) const {
    std::map<int, Eigen::Vector3d> positions;
    for (const auto& [id, d] : drones_) {
      const auto t = trajectories_.find(id);
      positions[id] = t == trajectories_.end() ? d.vehicle.state().p : Eigen::Vector3d(t->second.position(t->second.local_time(t_ns)));
    }
    return positions;
  }

  void plan_dvs(std::int64_t now) {
    const auto& assignment = paas_.assignment();
    if (!assignment) return;
    const std::int64_t start_ns = now + to_ns(options_.guidance_lead_s);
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
    if (!plan.trajectory.empty()) dvs_ = plan.trajectory;
  }

  // The SF baseline's stand-in for the guidance, at its rate and on the same map: the global path
  // from the formation's centre as it will be when the agents' next plans start.
  void update_global_path(std::int64_t now) {
    if (drones_.empty()) return;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& [id, p] : positions_at(now + to_ns(options_.agent_lead_s) + kPlanPeriod / 2)) centre += p;
    centre /= static_cast<double>(drones_.size());
    // Aliasing: the field is the map's member, and the path keeps the whole map alive through it.
    std::shared_ptr<const map::DistanceField> field = map_ ? std::shared_ptr<const map::DistanceField>(map_, &map_->field()) : nullptr;
    const auto status = timed("global_path", [&] { return global_path_->update(std::move(field), centre); });
    if (status == planner::GlobalPath::Update::NoPath && !path_lost_)
      spdlog::warn("t = {:.2f} s: no global path to the goal on the swarm map, the last one stays", to_s(now));
    path_lost_ = status == planner::GlobalPath::Update::NoPath;
  }

  // One after the other in id order, each against the latest plans of all the others: agents on a
  // network replan at different instants (two at the very same one is a race that only dg-launch
  // shows). [decision] Not side by side against the cycle before's plans: measured with
  // `dg-bench missions`, that was 2x faster on 2 cores but the agents, planning against plans
  // 0.2 s old, recovered slower (heart20 +4: 10.8 s against 6.6 s) and once collided. The EDTs,
  // which need no plan, are computed on the other threads meanwhile, in id order, and a replan
  // waits only for its own drone's. A new plan that conflicts with another agent's current one
  // makes that agent replan at once, as dg-agent does on receipt, at most planner::kMaxConflictReplans extra times
  // per cycle.
  void plan_agents(std::int64_t now) {
    const std::vector<Drone*> drones = drone_list();
    std::mutex mutex;
    std::condition_variable edt_done;
    std::vector<char> ready(drones.size(), 0);
    std::atomic<std::size_t> next_edt{0};
    const auto edts = [&] {
      for (std::size_t k; (k = next_edt++) < drones.size();) {
        timed("edt", [&] { return &drones[k]->agent.local_map().field(); });  // apart from the replan
        const std::lock_guard<std::mutex> lock(mutex);
        ready[k] = 1;
        edt_done.notify_all();
      }
    };
    const auto replans = [&] {
      std::deque<std::size_t> queue;
      std::vector<int> extra(drones.size(), 0);
      for (std::size_t k = 0; k < drones.size(); ++k)
        if (drones[k]->late(options_.late_replans))
          extra[k] = planner::kMaxConflictReplans;  // nor any conflict replan
        else
          queue.push_back(k);
      while (!queue.empty()) {
        const std::size_t k = queue.front();
        queue.pop_front();
        {
          std::unique_lock<std::mutex> lock(mutex);
          edt_done.wait(lock, [&] { return ready[k] != 0; });
        }
        Drone& d = *drones[k];
        adopt(now, d, replan(now, d));
        const traj::Trajectory& plan = trajectories_.at(d.agent.id());
        for (std::size_t o = 0; o < drones.size(); ++o)
          if (o != k && extra[o] < planner::kMaxConflictReplans && std::find(queue.begin(), queue.end(), o) == queue.end() &&
              drones[o]->agent.conflicts(now, plan)) {
            ++extra[o];
            queue.push_back(o);
          }
      }
    };
    // The EDT tasks come first: on one thread they all run before the replans, which wait for them.
    // The swarm map's inserts, if the scans left any, take the first thread the EDTs free.
    std::vector<std::function<void()>> tasks(std::size_t(std::max(1, pool_.threads() - 1)), edts);
    tasks.emplace_back(replans);
    tasks.emplace_back([this] { insert_clouds(); });
    pool_.run(tasks);
  }

  planner::PlanResult replan(std::int64_t now, Drone& d) const {
    const sim::VehicleState& x = d.vehicle.state();
    const std::int64_t t0 = now + to_ns(options_.agent_lead_s);
    const auto& assignment = paas_.assignment();
    const formation::Assignment* a = assignment ? &*assignment : nullptr;
    return options_.formation == FormationMethod::Dvs
               ? d.agent.plan(t0, {x.p, x.v, x.a}, a, dvs_ ? &*dvs_ : nullptr, trajectories_)
               : d.agent.plan_to_goal(t0, {x.p, x.v, x.a}, a, *global_path_, trajectories_);
  }

  void adopt(std::int64_t now, Drone& d, planner::PlanResult result) {
    record("agent", result.solve_ms);
    if (result.status != planner::PlanStatus::Ok)
      spdlog::debug("t = {:.2f} s: agent {}: {} (candidate: {}, obstacle {:.2f} m, agents {:.2f} m, speed {:.2f}, "
                    "accel {:.2f})",
                    to_s(now), d.agent.id(), planner::to_string(result.status), result.solved ? "rejected" : "none",
                    result.candidate.obstacle, result.candidate.agents, result.candidate.speed, result.candidate.accel);
    d.vehicle.set_plan(result.trajectory);
    trajectories_[d.agent.id()] = std::move(result.trajectory);
  }

  std::vector<Drone*> drone_list() {
    std::vector<Drone*> out;
    for (auto& [id, d] : drones_) out.push_back(&d);
    return out;
  }

  // One 10 ms sample of DESIGN §8; returns e_dist against the current assignment.
  double measure(std::int64_t now) {
    std::map<int, DroneState> states;
    for (const auto& [id, d] : drones_) states[id] = {d.vehicle.state().p, d.vehicle.state().v};
    std::optional<Eigen::VectorXd> sigma;
    if (dvs_) sigma = dvs_->position(dvs_->local_time(now));
    return meter_.sample(to_s(now), states, sigma);
  }

  const scenario::Scenario& sc_;
  const RunOptions& options_;
  std::uint64_t seed_;
  formation::Paas paas_;
  guidance::Guidance guidance_;
  map::Mapper mapper_;
  std::shared_ptr<const map::OccupancyMap> map_;
  std::vector<std::optional<planner::ForwardedCloud>> clouds_;  // from the last scans, for the swarm map
  std::map<int, Drone> drones_;
  std::map<int, traj::Trajectory> trajectories_;  // every agent's latest plan
  std::optional<traj::Trajectory> dvs_;
  std::string last_hold_;
  std::optional<planner::GlobalPath> global_path_;  // Laplacian only
  bool path_lost_ = false;                          // the last update found no path
  std::int64_t now_ = 0;  // mission clock, ns
  std::optional<Recording> recording_;
  MissionMeter meter_;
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
