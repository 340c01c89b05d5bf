// The in-process runner on the short shipped missions, one per kind of event (join, leave, gap),
// and what a user relies on: same inputs, same numbers (whatever the threads); the run folder holds
// what flew.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "formation/shape.hpp"
#include "runner/meter.hpp"
#include "runner/mission.hpp"
#include "scenario/scenario.hpp"
#include "support/command.hpp"

namespace dg::runner {
namespace {

const std::string kScenarios = DG_SCENARIOS_DIR;

metrics::Summary fly(const std::string& name, RunOptions options = {}) {
  return run_mission(scenario::load_scenario(kScenarios + "/" + name + ".yaml"), options);
}

// The plan flown exactly, where a test compares against it (the default is sim::kDefaultLevel).
RunOptions ideal() {
  RunOptions o;
  o.disturbance = sim::Level::Ideal;
  return o;
}

void expect_safe_success(const metrics::Summary& s, const char* name) {
  EXPECT_TRUE(s.success) << name;
  EXPECT_EQ(s.collisions.obstacle, 0) << name;
  EXPECT_EQ(s.collisions.agent, 0) << name;
  EXPECT_GE(s.min_agent_distance, 0.4) << name << ": 2 r_a";
  EXPECT_LT(s.e_dist_final, metrics::kFormedError) << name << ": it ends in formation";
  ASSERT_TRUE(s.t_f) << name;
}

// Paper V-D: a triangle of 3 joined by a fourth at t = 2 s, formed again within 3 s.
TEST(Runner, JoinRecoversWithinThreeSeconds) {
  const auto s = fly("triangle3-join");
  expect_safe_success(s, "triangle3-join");
  ASSERT_EQ(s.recovery.size(), 1u);
  EXPECT_EQ(s.recovery[0].kind, "join");
  EXPECT_EQ(s.recovery[0].n_before, 3);
  EXPECT_EQ(s.recovery[0].n_after, 4);
  ASSERT_TRUE(s.recovery[0].seconds);
  EXPECT_LE(*s.recovery[0].seconds, 3.0);
  EXPECT_GT(s.compute.at("agent").max_ms, 0.0);
  EXPECT_GT(s.compute.at("guidance").max_ms, 0.0);
}

// Paper V-D: 4 drones, one leaves at t = 2.3 s.
TEST(Runner, LeaveRecoversWithinThreeSeconds) {
  const auto s = fly("diamond4-leave");
  expect_safe_success(s, "diamond4-leave");
  ASSERT_EQ(s.recovery.size(), 1u);
  EXPECT_EQ(s.recovery[0].n_after, 3);
  ASSERT_TRUE(s.recovery[0].seconds);
  EXPECT_LE(*s.recovery[0].seconds, 3.0);
}

// Paper Fig. 1: 4 drones 3.5 m wide through a 1.7 m gap, on the swarm map of their own scans.
TEST(Runner, GapIsPassedClearOfTheWall) {
  const auto s = fly("diamond4-gap1.7");
  expect_safe_success(s, "diamond4-gap1.7");
  EXPECT_GE(s.min_obstacle_clearance, 0.2) << "r_a";
  ASSERT_FALSE(s.scale.empty());
}

// decisions.md D44: eight drones in a half disc, whose slot centroid is 0.64 m from its circumscribed
// circle's centre, fly to the goal in the open. They count as arrived only if the DVS puts there
// the point the metrics take for the swarm's place; when the two differed the mission ran its 20 s
// formed 0.64 m beside the goal and failed.
TEST(Runner, OffCentreShapeArrives) {
  const auto sc = scenario::load_scenario(std::string(DG_TEST_DATA) + "/half-disc8.yaml");
  const auto s = run_mission(sc);
  expect_safe_success(s, "half-disc8");
  EXPECT_LT(s.sim_seconds, sc.time_limit) << "the mission ends once formed at the goal";
}

nlohmann::json without_wall_times(const metrics::Summary& s) {
  nlohmann::json j = metrics::to_json(s);
  j.erase("compute");
  j.erase("wall_seconds");
  return j;
}

TEST(Runner, SameInputsSameMetrics) {
  RunOptions noisy;
  noisy.vehicle = sim::VehicleParams::Model::SecondOrder;
  noisy.accel_noise = 0.2;
  noisy.threads = 1;
  const auto a = fly("triangle3-join", noisy);
  noisy.threads = 3;  // drones sense and plan side by side: the same numbers
  const auto b = fly("triangle3-join", noisy);
  EXPECT_EQ(without_wall_times(a), without_wall_times(b));
  noisy.seed = 12345;
  EXPECT_NE(without_wall_times(fly("triangle3-join", noisy)), without_wall_times(a)) << "the seed drives the noise";
}

// The lagging, noisy vehicle still flies the mission safely.
TEST(Runner, SecondOrderVehicleFliesTheMissionToo) {
  RunOptions options;
  options.vehicle = sim::VehicleParams::Model::SecondOrder;
  options.accel_noise = 0.2;
  const auto s = fly("diamond4-leave", options);
  expect_safe_success(s, "diamond4-leave, second order");
  EXPECT_NE(s.min_agent_distance, fly("diamond4-leave", ideal()).min_agent_distance) << "not the ideal flight";
}

// A disturbance level flies the same for a seed, and another flight for another seed.
TEST(Runner, ADisturbanceLevelIsDeterministicForASeed) {
  RunOptions outdoor;
  outdoor.disturbance = sim::Level::Outdoor;
  outdoor.threads = 1;
  const auto a = fly("triangle3-join", outdoor);
  outdoor.threads = 3;
  EXPECT_EQ(without_wall_times(fly("triangle3-join", outdoor)), without_wall_times(a));
  EXPECT_NE(without_wall_times(a), without_wall_times(fly("triangle3-join", ideal()))) << "not the ideal flight";
  outdoor.seed = 12345;
  EXPECT_NE(without_wall_times(fly("triangle3-join", outdoor)), without_wall_times(a));
}

// The forest at `outdoor`: without the last-line filter a pair came 0.382 m close (seed 3 of the
// scenario, 2026-12-23); with it, no collision, and the filter says what it did.
TEST(Runner, TheForestAtOutdoorHasNoCollisionWithTheSafetyFilter) {
  RunOptions outdoor;
  outdoor.disturbance = sim::Level::Outdoor;
  const auto s = fly("forest-random", outdoor);
  expect_safe_success(s, "forest-random, outdoor");
  ASSERT_TRUE(s.safety_filter);
  EXPECT_GT(s.safety_filter->activations, 0);
  EXPECT_LT(s.safety_filter->activations, s.safety_filter->calls / 2) << "a filter that flies the mission itself";
  EXPECT_FALSE(fly("triangle3-join", ideal()).safety_filter) << "the ideal vehicle has no loop to filter";
}

// Only a large drift, on ideal tracking: the planners fly on their estimates, so every drone truly
// flies off its plan by its drift, and the metrics measure where the drones truly are.
TEST(Runner, TheMetricsMeasureTheTruthNotTheDriftingEstimate) {
  const auto sc = scenario::load_scenario(kScenarios + "/diamond4-leave.yaml");
  params::Params p = sc.params;
  sim::LevelParams& level = p.disturbance[static_cast<std::size_t>(sim::Level::Outdoor)];
  level = p.level(sim::Level::Ideal);
  level.disturbance.localisation.drift = 0.3;
  level.disturbance.localisation.drift_tau = 30.0;
  const auto dir = std::filesystem::temp_directory_path() / ("dg-run-drift-" + std::to_string(getpid()));
  RunOptions options;
  options.params = p;
  options.disturbance = sim::Level::Outdoor;
  options.out_dir = dir.string();
  const auto s = run_mission(sc, options);
  // The recorded states at t = 0 are the true ones: the start, where each odometry says the drone
  // is, less that drone's drift.
  std::ifstream states(dir / "states.csv");
  std::string line;
  std::getline(states, line);
  const sim::Flight flight = sim::flight(p.vehicle, level);
  for (int id = 0; id < sc.agents.count; ++id) {
    ASSERT_TRUE(std::getline(states, line));
    std::istringstream row(line);
    std::array<double, 5> v{};
    for (double& x : v) {
      std::string cell;
      std::getline(row, cell, ',');
      x = std::stod(cell);
    }
    ASSERT_EQ(v[0], 0.0);
    ASSERT_EQ(v[1], id);
    const Eigen::Vector3d truth = sim::make_vehicle(flight, sc.seed, id, sc.start[id], 0).state().p;
    EXPECT_LT((Eigen::Vector3d(v[2], v[3], v[4]) - truth).norm(), 1e-6) << id;
    EXPECT_GT((truth - sc.start[id]).norm(), 0.05) << id << ": its drift";
  }
  // In their estimates the drones form as ever; truly they do not.
  EXPECT_LT(fly("diamond4-leave").e_dist_final, metrics::kFormedError);
  EXPECT_GT(s.e_dist_final, metrics::kFormedError);
  std::filesystem::remove_all(dir);
}

// The late-host stress: drones miss about that share of their replans, the same ones whatever the
// threads, and this mission is still flown safely with 30 % of them missed.
TEST(Runner, LateReplansAreMissedReproduciblyAndTheMissionStaysSafe) {
  const auto base = fly("diamond4-leave");
  RunOptions late;
  late.late_replans = 0.3;
  late.threads = 1;
  const auto a = fly("diamond4-leave", late);
  expect_safe_success(a, "diamond4-leave, 30 % of replans missed");
  const double share = double(a.compute.at("agent").calls) / double(base.compute.at("agent").calls);
  EXPECT_GT(share, 0.5);
  EXPECT_LT(share, 0.85);
  late.threads = 3;
  EXPECT_EQ(without_wall_times(fly("diamond4-leave", late)), without_wall_times(a));
  late.late_replans = 1.0;
  EXPECT_THROW(fly("diamond4-leave", late), std::invalid_argument);
}

std::size_t lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(Runner, RunFolderKeepsTheFlight) {
  const auto dir = std::filesystem::temp_directory_path() / ("dg-run-test-" + std::to_string(getpid()));
  RunOptions options;
  options.out_dir = dir.string();
  const auto s = fly("diamond4-leave", options);
  for (const char* f : {"states.csv", "dvs.csv", "safety.csv", "events.jsonl", "assignments.jsonl", "map.jsonl",
                        "world.json", "metrics.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream metrics(dir / "metrics.json");
  EXPECT_EQ(nlohmann::json::parse(metrics), metrics::to_json(s));
  std::ifstream world(dir / "world.json");
  const auto w = nlohmann::json::parse(world);
  EXPECT_EQ(w["agent_radius"], 0.2);
  EXPECT_EQ(w["goal"].size(), 3u);
  EXPECT_TRUE(w["boxes"].is_array() && w["cylinders"].is_array());
  EXPECT_EQ(lines(dir / "events.jsonl"), 2u) << "the start and the leave";
  EXPECT_EQ(lines(dir / "assignments.jsonl"), 2u);
  // 100 Hz safety samples; 20 Hz states of 4 drones, then 3.
  const auto ticks = static_cast<std::size_t>(std::llround(s.sim_seconds * 100)) + 1;
  EXPECT_EQ(lines(dir / "safety.csv"), ticks + 1);
  const std::size_t records = lines(dir / "states.csv") - 1;
  EXPECT_GT(records, 3 * (ticks / 5));
  EXPECT_LT(records, 4 * (ticks / 5 + 1) + 1);
  std::filesystem::remove_all(dir);
}

// A diamond of three that a fourth drone joins, and a meter for them.
struct DiamondJoin {
  static formation::Assignment diamond(int n) {
    const std::vector<Eigen::Vector3d> at{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    std::vector<int> ids(n);
    for (int i = 0; i < n; ++i) ids[i] = i;
    return formation::assign(formation::make_formation(formation::builtin_shape("diamond4"), n), ids,
                             std::vector<Eigen::Vector3d>(at.begin(), at.begin() + n));
  }
  static std::map<int, DroneState> at_slots(const formation::Assignment& a) {
    std::map<int, DroneState> drones;
    for (const auto& slot : a.slots) drones[slot.agent].p = formation::slot_world(a, slot, {});
    return drones;
  }
  // The mission's start JOIN of the first three, told as the runner and dg-record tell it.
  DiamondJoin() {
    meter.event(
        0.0, formation::SwarmEvent{9, formation::SwarmEvent::Kind::Join, {0, 1, 2}, {{0, 0, 1}, {1, 0, 1}, {2, 0, 1}}},
        false);
  }
  const formation::Assignment three = diamond(3), four = diamond(4);
  MissionMeter meter{sim::World(Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-50), Eigen::Vector3d::Constant(50))),
                     0.2, Eigen::Vector3d(40, 0, 1)};
};

// Over DDS dg-record hears a join before dg-paas's new assignment: the recovery is measured from
// the event against that new assignment, not declared at once against the old one (which has no
// place for the joiner and so sees the old swarm formed).
TEST(MissionMeter, RecoveryWaitsForTheAssignmentThatFollowsTheEvent) {
  DiamondJoin j;
  auto joined = DiamondJoin::at_slots(j.three);
  joined[3].p = {20, 20, 1};
  j.meter.assignment(0.0, j.three);
  for (int k = 0; k <= 250; ++k) {  // 10 ms samples
    const double t = k / 100.0;
    if (k == 100) j.meter.event(t, formation::SwarmEvent{1, formation::SwarmEvent::Kind::Join, {3}, {{20, 20, 1}}});
    if (k == 200) j.meter.assignment(t, j.four);
    // Until 2.5 s the joiner hovers far away: formed by the old count, not by the new one.
    j.meter.sample(t,
                   k < 100   ? DiamondJoin::at_slots(j.three)
                   : k < 250 ? joined
                             : DiamondJoin::at_slots(j.four),
                   std::nullopt);
  }
  const auto s = j.meter.summary(60);
  ASSERT_EQ(s.recovery.size(), 1u);
  ASSERT_TRUE(s.recovery[0].seconds);
  EXPECT_NEAR(*s.recovery[0].seconds, 1.5, 1e-9);
}

// Over DDS the new assignment can also come before dg-record hears the joiner's odometry: a swarm
// with an assigned member it has not heard from is not formed (a pentagram join of 10 multi-process
// "recovered" in 0.02 s, on the 80 it could see).
TEST(MissionMeter, AnAssignedDroneNotYetHeardFromKeepsTheSwarmUnformed) {
  DiamondJoin j;
  // The three in the slots the four-drone assignment gives them; the joiner unheard until 2 s.
  const std::map<int, DroneState> drones = DiamondJoin::at_slots(j.four);
  std::map<int, DroneState> without_joiner = drones;
  without_joiner.erase(3);
  j.meter.assignment(0.0, j.three);
  j.meter.event(1.0, formation::SwarmEvent{1, formation::SwarmEvent::Kind::Join, {3}, {{1, 1, 1}}});
  j.meter.assignment(1.0, j.four);
  for (int k = 100; k <= 250; ++k) j.meter.sample(k / 100.0, k < 200 ? without_joiner : drones, std::nullopt);
  const auto s = j.meter.summary(60);
  ASSERT_EQ(s.recovery.size(), 1u);
  ASSERT_TRUE(s.recovery[0].seconds);
  EXPECT_NEAR(*s.recovery[0].seconds, 1.0, 1e-9);
}

// A swarm in its new shape whose DVS has not reached the new scale has not recovered: the mission
// is not done, and a run that ends so is not a success, and says why.
TEST(MissionMeter, AnEventRecoversOnlyInShapeAndAtItsNewScale) {
  DiamondJoin j;
  j.meter.assignment(0.0, j.three);
  j.meter.event(1.0, formation::SwarmEvent{1, formation::SwarmEvent::Kind::Join, {3}, {{1, 1, 1}}});
  j.meter.assignment(1.0, j.four);
  formation::Dvs small;
  small.r = 0.9 * j.four.r;  // 10 % short of PAAS's scale, beyond kScaleTolerance
  for (int k = 100; k <= 200; ++k) j.meter.sample(k / 100.0, DiamondJoin::at_slots(j.four), small);
  EXPECT_FALSE(j.meter.done(2));
  auto s = j.meter.summary(60);
  ASSERT_EQ(s.recovery.size(), 1u);
  EXPECT_TRUE(s.recovery[0].seconds);  // in shape at once
  EXPECT_FALSE(s.success);
  ASSERT_FALSE(s.failures.empty());
  EXPECT_EQ(s.failures[0], "the join at 1.00 s (3 -> 4) never recovered its scale");
  formation::Dvs there = small;
  there.r = j.four.r;
  j.meter.sample(2.01, DiamondJoin::at_slots(j.four), there);
  s = j.meter.summary(60);
  ASSERT_TRUE(s.recovery[0].scale_seconds);
  EXPECT_NEAR(*s.recovery[0].scale_seconds, 1.01, 1e-9);
  EXPECT_EQ(s.failures, std::vector<std::string>{"the swarm never formed at the goal"});  // (40, 0, 1) is far
}

// A drone dg-paas takes as gone for its planner's silence still flies, and flying into it is a
// collision; one that left on command is gone, and where its last odometry put it counts no more.
TEST(MissionMeter, ADroneTakenAsGoneForItsSilenceIsStillMeasured) {
  const auto rammed = [](const char* reason) {
    DiamondJoin j;
    j.meter.assignment(0.0, j.three);
    formation::SwarmEvent leave{1, formation::SwarmEvent::Kind::Leave, {2}, {}};
    leave.reason = reason;
    j.meter.event(1.0, leave);
    std::map<int, DroneState> drones = DiamondJoin::at_slots(j.three);
    drones[1].p = drones[2].p + Eigen::Vector3d(0.1, 0, 0);  // 0.1 m apart, under 2 r_a
    for (int k = 100; k <= 150; ++k) j.meter.sample(k / 100.0, drones, std::nullopt);
    return j.meter.summary(60).collisions.agent;
  };
  EXPECT_GT(rammed(formation::kReasonPlannerLost), 0);
  EXPECT_GT(rammed(formation::kReasonNeverHeard), 0);
  EXPECT_EQ(rammed("operator"), 0);
}

// dg-run as a user meets it: a bad file is an error naming the file and the key, exit code 2.
TEST(DgRun, BadScenarioNamesFileAndKey) {
  const auto file = std::filesystem::temp_directory_path() / ("dg-run-bad-" + std::to_string(getpid()) + ".yaml");
  std::ifstream good(kScenarios + "/diamond4-leave.yaml");
  std::stringstream text;
  text << good.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("radius: 0.2"), 11, "radius: -1");
  std::ofstream(file) << yaml;
  const auto [code, printed] = test::run_command_line(std::string(DG_RUN) + " " + file.string() + " --inproc");
  std::filesystem::remove(file);
  EXPECT_EQ(code, 2) << printed;
  EXPECT_NE(printed.find(file.string()), std::string::npos) << printed;
  EXPECT_NE(printed.find("agents.radius"), std::string::npos) << printed;
}

// Two drones flying side by side 0.6 m apart at 2 m/s, whose latest odometry is 0.135 s apart in
// time (the multi-process case of meter.hpp): taken as heard they look 0.27 m closer than they are.
TEST(StatesAt, DronesHeardAtDifferentTimesAreComparedAtOneTime) {
  const Eigen::Vector3d v(2.0, 0.0, 0.0);
  auto at = [&](double t, double y) {
    return StampedState{std::int64_t(t * 1e9), {Eigen::Vector3d(2.0 * t, y, 1.5), v}};
  };
  const std::map<int, StampedState> heard{{1, at(10.0, 0.0)}, {2, at(10.135, 0.6)}};
  const std::int64_t t_ns = 10'090'000'000;
  const std::map<int, DroneState> s = states_at(heard, t_ns);
  EXPECT_NEAR((s.at(1).p - s.at(2).p).norm(), 0.6, 1e-9);
  EXPECT_NEAR(s.at(1).p.x(), 2.0 * 10.09, 1e-9);
  // A drone not heard from for longer is held where 0.1 s carries it, not flown on forever.
  const std::map<int, DroneState> late = states_at(heard, 12'000'000'000);
  EXPECT_NEAR(late.at(1).p.x(), 2.0 * 10.1, 1e-9);
}

}  // namespace
// An event PAAS refuses, or one that changes nothing, gets no new assignment: the meter judges it
// by PAAS's own rule, lists it with why, and waits for no recovery of it (a LEAVE of unknown ids
// kept a mission from ever being done).
TEST(MissionMeter, EventsPaasRefusesOrThatChangeNothingAreListedAndNeedNoRecovery) {
  DiamondJoin j;
  j.meter.assignment(0.0, j.three);
  j.meter.event(1.0, formation::SwarmEvent{2, formation::SwarmEvent::Kind::Leave, {900, 901}, {}});
  j.meter.event(1.5, formation::SwarmEvent{3, formation::SwarmEvent::Kind::Join, {7}, {{1e300, 0, 1.5}}});
  j.meter.event(1.7, formation::SwarmEvent{2, formation::SwarmEvent::Kind::Leave, {0}, {}});  // id seen: ignored
  for (int k = 100; k <= 200; ++k) j.meter.sample(k / 100.0, DiamondJoin::at_slots(j.three), std::nullopt);
  const auto s = j.meter.summary(60);
  EXPECT_TRUE(s.recovery.empty());
  EXPECT_EQ(s.failures, std::vector<std::string>{"the swarm never formed at the goal"});  // (40, 0, 1) is far
  ASSERT_EQ(s.refused_events.size(), 2u);
  EXPECT_EQ(s.refused_events[0].kind, "leave");
  EXPECT_EQ(s.refused_events[0].reason, "unknown: [900, 901]");
  EXPECT_EQ(s.refused_events[1].agents, std::vector<int>{7});
  EXPECT_NE(s.refused_events[1].reason.find("is outside ±1100 m"), std::string::npos) << s.refused_events[1].reason;
}

}  // namespace dg::runner
