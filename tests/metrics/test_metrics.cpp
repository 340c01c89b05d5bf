#include "metrics/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dg::metrics {
namespace {

using Eigen::Vector3d;

constexpr double kRa = 0.2;

sim::World empty_world() { return sim::World(Eigen::AlignedBox3d(Vector3d(-20, -20, 0), Vector3d(20, 20, 5))); }

// A box whose +x face is the plane x = 0.
sim::World wall_world() {
  sim::World w = empty_world();
  w.add(sim::Box{Vector3d(-5, -5, 0), Vector3d(0, 5, 5)});
  return w;
}

TEST(Collision, ObstacleGrazeJustInsideRadiusCountsJustOutsideDoesNot) {
  const double eps = 1e-6;
  MetricsRecorder inside(wall_world(), kRa), outside(wall_world(), kRa);
  inside.add_sample(0.0, {{0, Vector3d(kRa - eps, 0, 2)}});
  outside.add_sample(0.0, {{0, Vector3d(kRa + eps, 0, 2)}});
  EXPECT_EQ(inside.collisions().obstacle, 1);
  EXPECT_EQ(outside.collisions().obstacle, 0);
  EXPECT_NEAR(inside.min_obstacle_clearance(), kRa - eps, 1e-12);
  EXPECT_NEAR(outside.min_obstacle_clearance(), kRa + eps, 1e-12);
}

TEST(Collision, AgentPairJustInsideTwoRadiiCountsJustOutsideDoesNot) {
  const double eps = 1e-6;
  MetricsRecorder inside(empty_world(), kRa), outside(empty_world(), kRa);
  inside.add_sample(0.0, {{3, Vector3d(0, 0, 2)}, {7, Vector3d(2 * kRa - eps, 0, 2)}});
  outside.add_sample(0.0, {{3, Vector3d(0, 0, 2)}, {7, Vector3d(2 * kRa + eps, 0, 2)}});
  EXPECT_EQ(inside.collisions().agent, 1);
  EXPECT_EQ(outside.collisions().agent, 0);
  EXPECT_NEAR(inside.min_agent_distance(), 2 * kRa - eps, 1e-12);
  EXPECT_EQ(inside.collisions().obstacle, 0);
  EXPECT_TRUE(std::isinf(inside.min_obstacle_clearance()));  // no obstacles
}

TEST(Collision, SampleMinimaAreOfTheLastSampleOnly) {
  MetricsRecorder rec(wall_world(), kRa);
  rec.add_sample(0.00, {{0, Vector3d(0.5, 0, 2)}, {1, Vector3d(1.0, 0, 2)}});
  rec.add_sample(0.01, {{0, Vector3d(2.0, 0, 2)}, {1, Vector3d(4.0, 0, 2)}});
  EXPECT_NEAR(rec.sample_obstacle_clearance(), 2.0, 1e-12);
  EXPECT_NEAR(rec.sample_agent_distance(), 2.0, 1e-12);
  EXPECT_NEAR(rec.min_obstacle_clearance(), 0.5, 1e-12);  // the run's minima keep the first sample
  EXPECT_NEAR(rec.min_agent_distance(), 0.5, 1e-12);
  rec.add_sample(0.02, {{0, Vector3d(2.0, 0, 2)}});
  EXPECT_TRUE(std::isinf(rec.sample_agent_distance())) << "one agent: nothing to measure";
}

TEST(Collision, EachEpisodeCountsOnceNotPerSample) {
  MetricsRecorder rec(wall_world(), kRa);
  // Agent 0 touches the wall for 5 samples, clears, touches again: two episodes. Agents 1 and 2
  // stay in contact with each other for all 12 samples: one episode.
  for (int k = 0; k < 12; ++k) {
    const bool touching = (k >= 2 && k < 7) || k >= 9;
    rec.add_sample(0.01 * k,
                   {{0, Vector3d(touching ? 0.1 : 1.0, 0, 2)}, {1, Vector3d(5, 0, 2)}, {2, Vector3d(5.3, 0, 2)}});
  }
  EXPECT_EQ(rec.collisions().obstacle, 2);
  EXPECT_EQ(rec.collisions().agent, 1);
  EXPECT_NEAR(rec.min_obstacle_clearance(), 0.1, 1e-12);
  EXPECT_NEAR(rec.min_agent_distance(), 0.3, 1e-12);
}

TEST(Collision, AgentThatLeavesAndRejoinsInContactStartsANewEpisode) {
  MetricsRecorder rec(empty_world(), kRa);
  const Vector3d a(0, 0, 2), b(0.1, 0, 2);
  rec.add_sample(0.00, {{0, a}, {1, b}});
  rec.add_sample(0.01, {{0, a}});          // 1 left
  rec.add_sample(0.02, {{0, a}, {1, b}});  // 1 is back, still too close
  EXPECT_EQ(rec.collisions().agent, 2);
}

// A thin pole at the origin passed at 10 m/s with the centre 0.15 m from its surface: in collision for
// 30 ms around t = 0.45 s, between the 10 Hz instants 0.4 and 0.5.
Vector3d past_pole(double t) { return Vector3d(-4.5 + 10.0 * t, 0.2, 2.0); }

sim::World pole_world() {
  sim::World w = empty_world();
  w.add(sim::Cylinder{Eigen::Vector2d(0, 0), 0.05, 0.0, 5.0});
  return w;
}

TEST(Collision, BriefContactBetween10HzInstantsIsFoundAt100Hz) {
  const sim::World world = pole_world();
  for (int k = 0; k <= 10; ++k) EXPECT_GT(world.distance(past_pole(0.1 * k)), kRa);  // 10 Hz misses it

  MetricsRecorder rec(world, kRa);
  for (int k = 0; k <= 100; ++k) rec.add_sample(0.01 * k, {{0, past_pole(0.01 * k)}});
  EXPECT_EQ(rec.collisions().obstacle, 1);
  EXPECT_LT(rec.min_obstacle_clearance(), kRa);
}

TEST(Collision, SamplingCoarserThan100HzIsRefused) {
  MetricsRecorder rec(pole_world(), kRa);
  rec.add_sample(0.0, {{0, past_pole(0.0)}});
  EXPECT_THROW(rec.add_sample(0.1, {{0, past_pole(0.1)}}), std::invalid_argument);
  EXPECT_THROW(rec.add_sample(0.0, {{0, past_pole(0.0)}}), std::invalid_argument);  // not advancing
  EXPECT_NO_THROW(rec.add_sample(0.01, {{0, past_pole(0.01)}}));
  EXPECT_THROW(rec.add_sample(0.02, {{0, Vector3d(NAN, 0, 0)}}), std::invalid_argument);
}

std::vector<Vector3d> hexagon_offsets() {
  std::vector<Vector3d> d{Vector3d::Zero()};
  for (int k = 0; k < 6; ++k) d.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0.0);
  return d;
}

double max_pairwise(const std::vector<Vector3d>& d) {
  double L = 0;
  for (const auto& a : d)
    for (const auto& b : d) L = std::max(L, (a - b).norm());
  return L;
}

TEST(FormationError, PerfectFormationIsZero) {
  const auto d = hexagon_offsets();
  EXPECT_NEAR(formation_error(d, d).error, 0.0, 1e-12);
}

TEST(FormationError, TranslatedAndScaledFormationIsZeroAndRecoversScale) {
  const auto d = hexagon_offsets();
  std::vector<Vector3d> p;
  for (const auto& x : d) p.push_back(1.7 * x + Vector3d(3, -2, 1.5));
  const FormationFit fit = formation_error(p, d);
  EXPECT_NEAR(fit.error, 0.0, 1e-9);
  EXPECT_NEAR(fit.scale, 1.7, 1e-9);
  EXPECT_NEAR((fit.translation - Vector3d(3, -2, 1.5)).norm(), 0.0, 1e-9);
}

TEST(FormationError, OneAgentOffByDeltaIsDeltaOverNL) {
  const auto d = hexagon_offsets();
  const double delta = 0.3;
  std::vector<Vector3d> p = d;
  p[2] += Vector3d(0, 0, delta);  // straight up: no scale or shift of the others can help
  const double expected = delta / (d.size() * max_pairwise(d));
  EXPECT_NEAR(formation_error(p, d).error, expected, 1e-7 * expected);
}

TEST(FormationError, RotationIsNotForgiven) {
  const auto d = hexagon_offsets();
  std::vector<Vector3d> p;
  for (const auto& x : d) p.emplace_back(-x.y(), x.x(), x.z());  // 90° about z
  EXPECT_GT(formation_error(p, d).error, 0.1);
}

// Brute force over s >= 0 and a planar t (the data are planar, so the optimal t_z is 0), coarse
// then fine around the best cell.
double grid_min(const std::vector<Vector3d>& p, const std::vector<Vector3d>& d) {
  auto f = [&](double s, double tx, double ty) {
    double sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) sum += (p[i] - s * d[i] - Vector3d(tx, ty, 0)).norm();
    return sum;
  };
  double bs = 1, bx = 0, by = 0, best = f(1, 0, 0);
  double span_s = 1.5, span_t = 2.0;
  for (int level = 0; level < 6; ++level) {
    const double cs = bs, cx = bx, cy = by;
    for (int i = -20; i <= 20; ++i)
      for (int j = -20; j <= 20; ++j)
        for (int k = -20; k <= 20; ++k) {
          const double s = std::max(0.0, cs + span_s * i / 20), x = cx + span_t * j / 20, y = cy + span_t * k / 20;
          const double v = f(s, x, y);
          if (v < best) best = v, bs = s, bx = x, by = y;
        }
    span_s /= 8;
    span_t /= 8;
  }
  return best / (p.size() * max_pairwise(d));
}

TEST(FormationError, MatchesBruteForceOnNoisyFormations) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.25);
  const auto d = hexagon_offsets();
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<Vector3d> p;
    for (const auto& x : d) p.push_back(1.3 * x + Vector3d(0.4 + noise(rng), -0.2 + noise(rng), 0));
    const double got = formation_error(p, d).error, brute = grid_min(p, d);
    EXPECT_LE(got, brute + 1e-12);
    EXPECT_NEAR(got, brute, 1e-6);
  }
}

TEST(FormationError, ScaleIsKeptPositiveForAMirroredFormation) {
  const auto d = hexagon_offsets();
  std::vector<Vector3d> p;
  for (const auto& x : d) p.push_back(-x);  // best unconstrained s would be -1
  const FormationFit fit = formation_error(p, d);
  EXPECT_GE(fit.scale, 0.0);
  EXPECT_NEAR(fit.error, grid_min(p, d), 1e-6);
  EXPECT_GT(fit.error, 0.1);
}

TEST(FormationError, EdgeCases) {
  EXPECT_EQ(formation_error({Vector3d(1, 2, 3)}, {Vector3d(0, 0, 0)}).error, 0.0);
  EXPECT_THROW(formation_error({}, {}), std::invalid_argument);
  EXPECT_THROW(formation_error({Vector3d::Zero()}, {}), std::invalid_argument);
  EXPECT_THROW(formation_error({Vector3d::Zero(), Vector3d::Ones()}, {Vector3d::Zero(), Vector3d::Zero()}),
               std::invalid_argument);
}

TEST(FlightTime, NeedsGoalReachedAndFormed) {
  FlightTimer timer(Vector3d(7, 0, 1.5));
  timer.add(1.0, Vector3d(0, 0, 1.5), 0.0);     // formed, far away
  timer.add(2.0, Vector3d(6.6, 0, 1.5), 0.2);   // within 0.5 m, deformed
  timer.add(2.5, Vector3d(6.8, 0, 1.5), 0.05);  // exactly the threshold is not formed
  timer.add(3.0, Vector3d(6.9, 0, 1.5), 0.04);
  timer.add(4.0, Vector3d(7.0, 0, 1.5), 0.0);
  ASSERT_TRUE(timer.t_goal() && timer.t_f());
  EXPECT_DOUBLE_EQ(*timer.t_goal(), 2.0);
  EXPECT_DOUBLE_EQ(*timer.t_f(), 3.0);

  FlightTimer never(Vector3d(7, 0, 1.5));
  never.add(1.0, Vector3d(6.0, 0, 1.5), 0.0);
  EXPECT_FALSE(never.t_goal());
  EXPECT_FALSE(never.t_f());
}

TEST(Recovery, MeasuredFromEachEventUntilFormed) {
  RecoveryTimer timer;
  timer.add(1.0, 0.0);  // before any event: nothing to recover
  timer.event(2.0, "join", 3, 4);
  timer.add(2.0, 0.3);
  timer.add(3.0, 0.1);
  timer.event(3.5, "join", 4, 6);  // overtakes the first before it recovered
  timer.add(4.0, 0.2);
  timer.add(5.5, 0.01);
  timer.event(8.0, "leave", 6, 5);
  timer.add(9.0, 0.2);  // never recovers
  const auto& r = timer.recoveries();
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].kind, "join");
  EXPECT_EQ(r[0].n_before, 3);
  EXPECT_EQ(r[0].n_after, 4);
  ASSERT_TRUE(r[0].seconds && r[1].seconds);
  EXPECT_DOUBLE_EQ(*r[0].seconds, 3.5);
  EXPECT_DOUBLE_EQ(*r[1].seconds, 2.0);
  EXPECT_FALSE(r[2].seconds);
}

// The paper's real-world threshold: formed below e_dist 0.1, reached on the way to 0.05.
TEST(Recovery, RealWorldIsUntilTheErrorIsBelowATenth) {
  RecoveryTimer timer;
  timer.event(2.0, "join", 3, 4);
  timer.add(3.0, 0.1);   // not below
  timer.add(3.5, 0.08);  // below 0.1, not 0.05
  timer.add(6.0, 0.04);
  timer.event(8.0, "leave", 4, 3);
  timer.add(9.0, 0.2);  // never recovers
  const auto& r = timer.recoveries();
  ASSERT_TRUE(r[0].real_world_seconds && r[0].seconds);
  EXPECT_DOUBLE_EQ(*r[0].real_world_seconds, 1.5);
  EXPECT_DOUBLE_EQ(*r[0].seconds, 4.0);
  EXPECT_FALSE(r[1].real_world_seconds);
}

TEST(Recovery, ScaleMeasuredUntilTheDvsFirstComesWithin2PercentOfPaas) {
  RecoveryTimer timer;
  timer.event(2.0, "join", 3, 4);
  timer.add_scale(2.5, 1.2, 1.0);    // 20 % off
  timer.event(3.0, "join", 4, 6);    // overtakes it: both now aim at the latest r
  timer.add_scale(3.5, 1.3, 1.35);   // 3.7 % off
  timer.add_scale(4.0, 1.33, 1.35);  // 1.5 % off: both have their scale
  timer.event(6.0, "leave", 6, 5);
  timer.add_scale(7.0, 1.35, 1.25);  // 8 % off, never closer
  const auto& r = timer.recoveries();
  ASSERT_TRUE(r[0].scale_seconds && r[1].scale_seconds);
  EXPECT_DOUBLE_EQ(*r[0].scale_seconds, 2.0);
  EXPECT_DOUBLE_EQ(*r[1].scale_seconds, 1.0);
  EXPECT_FALSE(r[2].scale_seconds);
  EXPECT_FALSE(r[0].seconds);  // e_dist is measured apart
}

TEST(Compute, MeanNearestRankMedianP99MaxAndCalls) {
  ComputeRecorder rec;
  for (int i = 100; i >= 1; --i) rec.add("dvs", i);
  rec.add("paas", 4.0);
  const auto stats = rec.stats();
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_DOUBLE_EQ(stats.at("dvs").mean_ms, 50.5);
  EXPECT_DOUBLE_EQ(stats.at("dvs").median_ms, 50.0);
  EXPECT_DOUBLE_EQ(stats.at("dvs").p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(stats.at("dvs").max_ms, 100.0);
  EXPECT_DOUBLE_EQ(stats.at("paas").p99_ms, 4.0);
  EXPECT_EQ(stats.at("dvs").calls, 100u);
  EXPECT_EQ(stats.at("paas").calls, 1u);
  EXPECT_THROW(rec.add("dvs", -1.0), std::invalid_argument);
}

// Success needs no collision, no drone out of the box, every event recovered in shape and (with a
// DVS) in scale, and the goal within the limit; each miss is one line saying what happened.
TEST(Success, EveryFailureIsSaid) {
  const std::vector<Recovery> recovered = {{5.0, "join", 7, 8, 1.25, 3.5, 1.0}};
  EXPECT_TRUE(mission_failures({0, 0}, 0, recovered, true, 30.0, 60.0).empty());
  EXPECT_EQ(mission_failures({1, 0}, 0, recovered, true, 30.0, 60.0),
            std::vector<std::string>{"1 obstacle collision(s)"});
  EXPECT_EQ(mission_failures({0, 2}, 0, recovered, true, 30.0, 60.0), std::vector<std::string>{"2 agent collision(s)"});
  EXPECT_EQ(mission_failures({0, 0}, 1, recovered, true, 30.0, 60.0),
            std::vector<std::string>{"1 time(s) a drone left the mission box"});
  EXPECT_EQ(mission_failures({0, 0}, 0, recovered, true, 61.0, 60.0),
            std::vector<std::string>{"the swarm formed at the goal after the time limit"});
  EXPECT_EQ(mission_failures({0, 0}, 0, recovered, true, std::nullopt, 60.0),
            std::vector<std::string>{"the swarm never formed at the goal"});
  // In shape but never at its scale: recovered only where no DVS flew.
  const std::vector<Recovery> shape_only = {{9.0, "leave", 12, 0, 0.0, std::nullopt, 0.0}};
  EXPECT_EQ(mission_failures({0, 0}, 0, shape_only, true, 30.0, 60.0),
            std::vector<std::string>{"the leave at 9.00 s (12 -> 0) never recovered its scale"});
  EXPECT_TRUE(mission_failures({0, 0}, 0, shape_only, false, 30.0, 60.0).empty());
  const std::vector<Recovery> never = {{9.0, "join", 3, 4, std::nullopt, std::nullopt, std::nullopt}};
  EXPECT_EQ(mission_failures({0, 0}, 0, never, true, 30.0, 60.0),
            std::vector<std::string>{"the join at 9.00 s (3 -> 4) never recovered its shape"});
}

// A drone outside the mission box is one episode until it is back.
TEST(MetricsRecorder, CountsEachTimeADroneLeavesTheMissionBox) {
  MetricsRecorder rec(sim::World(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 5))), 0.2);
  double t = 0.0;
  for (double x : {5.0, 10.5, 11.0, 9.0, 10.2, 5.0}) rec.add_sample(t += 0.01, {{0, {x, 5, 1}}, {1, {2, 2, 1}}});
  EXPECT_EQ(rec.outside_bounds(), 2);
}

TEST(Summary, JsonHasExactlyTheRunnerSchema) {
  Summary s;
  s.success = true;
  s.collisions = {1, 2};
  s.min_obstacle_clearance = std::numeric_limits<double>::infinity();
  s.min_agent_distance = 0.7;
  s.recovery = {{5.0, "join", 7, 8, 1.25, 3.5, 0.75}, {9.0, "leave", 8, 6, std::nullopt, std::nullopt, std::nullopt}};
  s.e_dist_final = 0.01;
  s.scale = {{0.0, 1.2, 1.0}};
  s.compute = {{"paas", {1.0, 1.5, 2.0, 3.0, 4}}};
  s.sim_seconds = 20;
  s.wall_seconds = 21;
  const nlohmann::json j = to_json(s);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"collisions", "compute", "dropped_samples", "e_dist_final", "failures",
                                            "min_agent_distance", "min_obstacle_clearance", "outside_bounds",
                                            "recovery", "refused_events", "safety_filter", "scale", "sim_seconds",
                                            "success", "t_f", "wall_seconds"}));
  EXPECT_EQ(j["collisions"], (nlohmann::json{{"obstacle", 1}, {"agent", 2}}));
  EXPECT_TRUE(j["min_obstacle_clearance"].is_null());
  EXPECT_TRUE(j["t_f"].is_null());
  EXPECT_TRUE(j["safety_filter"].is_null());
  s.safety_filter = FilterSummary{100, 7, 2.5};
  EXPECT_EQ(to_json(s)["safety_filter"], (nlohmann::json{{"calls", 100}, {"activations", 7}, {"max_correction", 2.5}}));
  EXPECT_EQ(j["recovery"][0], (nlohmann::json{{"t", 5.0},
                                              {"kind", "join"},
                                              {"n_before", 7},
                                              {"n_after", 8},
                                              {"seconds", 1.25},
                                              {"real_world_seconds", 0.75},
                                              {"scale_seconds", 3.5}}));
  EXPECT_TRUE(j["recovery"][1]["seconds"].is_null());
  EXPECT_TRUE(j["recovery"][1]["real_world_seconds"].is_null());
  EXPECT_TRUE(j["recovery"][1]["scale_seconds"].is_null());
  EXPECT_EQ(j["scale"][0], (nlohmann::json{{"t", 0.0}, {"r", 1.2}, {"alpha", 1.0}}));
  EXPECT_EQ(j["compute"]["paas"],
            (nlohmann::json{{"mean_ms", 1.0}, {"median_ms", 1.5}, {"p99_ms", 2.0}, {"max_ms", 3.0}, {"calls", 4}}));
  EXPECT_EQ(j["success"], true);
}

}  // namespace
}  // namespace dg::metrics
