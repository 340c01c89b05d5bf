// The disturbance model (sim/gauss_markov.hpp, the Vehicle's disturbance, sim/disturbance.hpp): the
// gust and drift process has the correlation and variance it claims, a level flies the same for a
// seed, the planners' estimate is off by the drift and late by the delay while the truth is not,
// and the parameter file's levels refuse bad numbers at their key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "params/params.hpp"
#include "sim/disturbance.hpp"
#include "util/yaml.hpp"

namespace {

using dg::sim::DisturbanceParams;
using dg::sim::GaussMarkov;
using dg::sim::Level;
using dg::sim::Vehicle;
using dg::sim::VehicleParams;
using dg::traj::Trajectory;
using Eigen::Vector3d;

constexpr std::int64_t kS = 1'000'000'000;  // ns
// A mission-clock-sized time, as dg-sim's: the processes are functions of absolute time.
constexpr std::int64_t kStart = 1'700'000'000'123'456'789;

Trajectory line(std::int64_t t0_ns, const Vector3d& p0, const Vector3d& v, double duration = 100.0) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
  c.row(0) = p0.transpose();
  c.row(1) = v.transpose();
  return Trajectory(t0_ns, Eigen::VectorXd::Constant(1, duration), c);
}

dg::sim::Flight level(Level l) {
  const dg::params::Params& p = dg::params::defaults();
  return dg::sim::flight(p.vehicle, p.level(l));
}

// Ideal tracking with only this localisation error and delay.
dg::sim::Flight ideal_with(double drift, double delay) {
  dg::sim::Flight f = level(Level::Ideal);
  f.disturbance.localisation.drift = drift;
  f.disturbance.localisation.drift_tau = 20.0;
  f.disturbance.delay = delay;
  return f;
}

TEST(GaussMarkov, HasTheStationaryVarianceAndTheExponentialCorrelationItClaims) {
  const double sigma = 0.7, tau = 1.0;
  const GaussMarkov g(sigma, tau, 5);
  constexpr std::int64_t kDt = 20'000'000;  // 20 ms: 50 samples per tau
  constexpr int kN = 250'000;               // 5000 s, 5000 correlation times
  std::vector<Vector3d> x(kN);
  for (int i = 0; i < kN; ++i) x[i] = g.value(kStart + i * kDt);
  const auto correlation = [&](int lag) {
    double c = 0.0;
    for (int i = 0; i + lag < kN; ++i) c += x[i].dot(x[i + lag]);
    return c / (3.0 * (kN - lag));
  };
  Vector3d mean = Vector3d::Zero();
  for (const Vector3d& v : x) mean += v;
  mean /= kN;
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.05 * sigma);
  const double var = correlation(0);
  // Grid values have sigma^2 exactly; the linear interpolation between them takes 0.7 % on average.
  EXPECT_NEAR(std::sqrt(var) / sigma, 1.0, 0.04);
  EXPECT_NEAR(correlation(50) / var, std::exp(-1.0), 0.04) << "one tau";
  EXPECT_NEAR(correlation(150) / var, std::exp(-3.0), 0.04) << "three taus";
  EXPECT_NEAR(correlation(5) / var, std::exp(-0.1), 0.02) << "a tenth of tau";
}

TEST(GaussMarkov, IsAFunctionOfTheSeedAndTheTimeWheneverItIsFirstAsked) {
  const GaussMarkov early(1.0, 2.0, 9), late(1.0, 2.0, 9), other(1.0, 2.0, 10);
  for (std::int64_t t = kStart; t < kStart + 100 * kS; t += 7'000'000) early.value(t);
  for (std::int64_t t = kStart + 100 * kS; t < kStart + 110 * kS; t += 13'000'000) {
    EXPECT_EQ(early.value(t), late.value(t));
    EXPECT_NE(early.value(t), other.value(t));
  }
  // Back in time, past what it keeps: the same values still.
  EXPECT_EQ(early.value(kStart + 3 * kS), GaussMarkov(1.0, 2.0, 9).value(kStart + 3 * kS));
  const std::int64_t t = kStart + 50 * kS + 1234567, h = 1000;
  EXPECT_LT((early.rate(t) - (early.value(t + h) - early.value(t - h)) / (2e-9 * h)).norm(), 1e-6);
}

TEST(Disturbance, ALevelFliesTheSameForASeedAndAnotherForAnotherSeed) {
  for (const Level l : {Level::Indoor, Level::Outdoor, Level::Gusty}) {
    const auto f = level(l);
    Vehicle a = dg::sim::make_vehicle(f, 7, 3, {0, 0, 1}, kStart),
            b = dg::sim::make_vehicle(f, 7, 3, {0, 0, 1}, kStart),
            c = dg::sim::make_vehicle(f, 8, 3, {0, 0, 1}, kStart);
    for (Vehicle* v : {&a, &b, &c}) v->set_plan(line(kStart, {0, 0, 1}, {1, 0, 0}));
    for (std::int64_t t = kStart; t <= kStart + 5 * kS; t += 10'000'000) {
      for (Vehicle* v : {&a, &b, &c}) v->advance(t);
      ASSERT_EQ(a.state().p, b.state().p) << dg::sim::to_string(l);
      ASSERT_EQ(a.estimate().p, b.estimate().p) << dg::sim::to_string(l);
      ASSERT_EQ(a.estimate().v, b.estimate().v) << dg::sim::to_string(l);
    }
    EXPECT_NE(a.state().p, c.state().p) << dg::sim::to_string(l);
    EXPECT_NE(a.estimate().p, c.estimate().p) << dg::sim::to_string(l);
  }
}

TEST(Disturbance, TheSharedGustPushesEveryDroneAlikeWheneverItJoined) {
  dg::sim::Flight f = level(Level::Outdoor);
  f.vehicle.accel_noise = 0.0;
  f.disturbance.localisation = {};
  const auto hover_error = [&](double shared, int id, std::int64_t joined) {
    dg::sim::Flight g = f;
    g.disturbance.wind.shared = shared;
    Vehicle v = dg::sim::make_vehicle(g, 1, id, {0, 0, 1}, joined);
    v.advance(kStart + 30 * kS);
    return Vector3d(v.state().p - Vector3d(0, 0, 1));
  };
  const Vector3d first = hover_error(1.0, 0, kStart), joiner = hover_error(1.0, 5, kStart + 12 * kS);
  EXPECT_GT(first.norm(), 1e-3);
  EXPECT_LT((first - joiner).norm(), 1e-9) << "the start has died away: the same gust, the same response";
  EXPECT_GT((hover_error(0.0, 0, kStart) - hover_error(0.0, 5, kStart)).norm(), 1e-3) << "each its own";
}

TEST(Disturbance, TheVehicleFliesOffItsPlanByTheDriftItsEstimateSaysNothingOf) {
  Vehicle v = dg::sim::make_vehicle(ideal_with(0.5, 0.0), 3, 1, {0, 0, 1}, kStart);
  const Trajectory plan = line(kStart, {0, 0, 1}, {1, 0.5, 0});
  v.set_plan(plan);
  double largest = 0.0;
  for (std::int64_t t = kStart; t <= kStart + 20 * kS; t += 10'000'000) {
    v.advance(t);
    const Vector3d planned = plan.position(plan.local_time(t));
    EXPECT_LT((v.estimate().p - planned).norm(), 1e-9);
    EXPECT_LT((v.estimate().v - Vector3d(1, 0.5, 0)).norm(), 1e-9);
    ASSERT_TRUE(v.registration_error());
    EXPECT_LT((v.state().p + *v.registration_error() - planned).norm(), 1e-9) << "scans registered where it thinks";
    largest = std::max(largest, (v.state().p - planned).norm());
  }
  EXPECT_GT(largest, 0.2) << "the truth is off by the drift";
}

TEST(Disturbance, TheOdometryIsTheStateOfDelayAgo) {
  const double delay = 0.03;
  Vehicle v = dg::sim::make_vehicle(ideal_with(0.0, delay), 3, 1, {0, 0, 1}, kStart);
  const Trajectory plan = line(kStart + kS, {0, 0, 1}, {2, 0, 0});
  v.set_plan(plan);
  for (std::int64_t t = kStart; t <= kStart + 3 * kS; t += 10'000'000) {
    v.advance(t);
    const std::int64_t seen = t - std::llround(delay * 1e9);
    const Vector3d then = seen < plan.t0_ns() ? Vector3d(0, 0, 1) : Vector3d(plan.position(plan.local_time(seen)));
    EXPECT_LT((v.estimate().p - then).norm(), 1e-9) << (t - kStart) * 1e-9;
  }
  EXPECT_GT((v.state().p - v.estimate().p).norm(), 0.05) << "2 m/s for 30 ms";
  EXPECT_FALSE(v.registration_error()) << "no localisation error: the scans are where they were taken";
}

TEST(Disturbance, WithoutADisturbanceTheEstimateIsTheTruth) {
  const auto f = level(Level::Ideal);
  Vehicle v = dg::sim::make_vehicle(f, 3, 1, {0, 0, 1}, kStart);
  v.set_plan(line(kStart, {0, 0, 1}, {1, 0, 0}));
  v.advance(kStart + 2 * kS);
  EXPECT_EQ(v.estimate().p, v.state().p);
  EXPECT_EQ(v.estimate().v, v.state().v);
  EXPECT_FALSE(v.registration_error());
}

TEST(Disturbance, AScanIsRegisteredWithTheEstimatedPosition) {
  dg::sim::World world(Eigen::AlignedBox3d(Vector3d(-10, -10, 0), Vector3d(10, 10, 4)));
  world.add(dg::sim::Box{{3, -4, 0}, {3.5, 4, 4}});
  dg::sim::LidarParams lp = dg::params::defaults().lidar;
  lp.range_noise = 0.0;
  dg::sim::Lidar off(lp), exact(lp);
  Vehicle v = dg::sim::make_vehicle(ideal_with(0.3, 0.0), 3, 1, {0, 0, 1.5}, kStart);
  v.advance(kStart + 7 * kS);
  const dg::sim::Scan registered = dg::sim::registered_scan(off, world, v);
  const dg::sim::Scan taken = exact.scan(world, v.state().p, Eigen::Quaterniond::Identity());
  const Vector3d e = *v.registration_error();
  EXPECT_GT(e.norm(), 0.01);
  EXPECT_LT((registered.origin - (taken.origin + e)).norm(), 1e-12);
  ASSERT_EQ(registered.points.size(), taken.points.size());
  for (std::size_t i = 0; i < taken.points.size(); ++i)
    EXPECT_LT((registered.points[i] - taken.points[i] - e.cast<float>()).norm(), 1e-5);
}

TEST(Disturbance, TheLevelsHoverAsDesignMdSays) {
  // design.md §4.8's table (dg-bench disturbance, 10 drones, 300 s): ordered, and near those figures.
  double previous = -1.0;
  for (const auto& [l, rms] : std::vector<std::pair<Level, double>>{
           {Level::Ideal, 0.0}, {Level::Indoor, 0.0126}, {Level::Outdoor, 0.067}, {Level::Gusty, 0.141}}) {
    const dg::sim::HoverError e = dg::sim::hover_error(level(l), 1, 10, 300.0);
    EXPECT_NEAR(e.rms, rms, 0.1 * rms + 1e-12) << dg::sim::to_string(l);
    EXPECT_GT(e.rms, previous) << dg::sim::to_string(l);
    previous = e.rms + 1e-12;
  }
}

TEST(Disturbance, BadNumbersAreRefusedWithTheReason) {
  const auto problem = [](auto change) {
    DisturbanceParams d = level(Level::Outdoor).disturbance;
    change(d);
    return dg::sim::problem(d);
  };
  EXPECT_EQ(problem([](DisturbanceParams&) {}), "");
  EXPECT_EQ(problem([](DisturbanceParams& d) { d.wind.shared = 1.5; }),
            "wind.shared must be in [0, 1]: it is a share of the variance");
  EXPECT_EQ(problem([](DisturbanceParams& d) { d.wind.tau = 0.0; }),
            "wind.tau must be within [5e-8, 1e9] s when wind.sigma is > 0");
  EXPECT_EQ(problem([](DisturbanceParams& d) { d.localisation.drift_tau = 0.0; }),
            "localisation.drift_tau must be within [5e-8, 1e9] s when localisation.drift is > 0");
  EXPECT_EQ(problem([](DisturbanceParams& d) { d.delay = NAN; }), "delay must be finite and >= 0");
  EXPECT_EQ(problem([](DisturbanceParams& d) { d.localisation.position_noise = -1.0; }),
            "localisation.position_noise must be finite and >= 0");
  DisturbanceParams d = level(Level::Outdoor).disturbance;
  d.wind.sigma = -1;
  EXPECT_THROW(Vehicle(Vector3d::Zero(), 0, level(Level::Outdoor).vehicle, d), std::invalid_argument);
}

// The error load() gives for a parameter file holding `text`.
std::string params_error(const std::string& text) {
  const auto file = std::filesystem::temp_directory_path() / ("dg-disturbance-" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file) << text;
  std::string what;
  try {
    dg::params::load(dg::params::defaults(), file.string());
  } catch (const dg::util::ConfigError& e) {
    what = e.what();
  }
  std::filesystem::remove(file);
  return file.string() + " | " + what;
}

TEST(Disturbance, TheParameterFileNamesTheKeyOfABadLevel) {
  const auto expect = [](const std::string& text, const std::string& message) {
    const std::string e = params_error(text);
    const std::string file = e.substr(0, e.find(" | "));
    EXPECT_NE(e.find(" | " + file + ": " + message), std::string::npos) << e;
  };
  expect("disturbance: {outdoor: {wind: {shared: 2}}}\n", "disturbance.outdoor.wind.shared: must be in [0, 1]");
  expect("disturbance: {gusty: {delay: -0.1}}\n", "disturbance.gusty.delay: must be >= 0");
  expect("disturbance: {indoor: {wind: {sigma: 0.5}}}\n",
         "disturbance.indoor: wind.tau must be within [5e-8, 1e9] s when wind.sigma is > 0");
  expect("disturbance: {outdoor: {vehicle: perfect}}\n", "disturbance.outdoor.vehicle: expected ideal or second-order");
  expect("disturbance: {windy: {delay: 0}}\n",
         "disturbance: unknown key 'windy' (known here: gusty, ideal, indoor, outdoor)");
  const std::string fine = params_error("disturbance: {outdoor: {wind: {sigma: 1.2}}}\n");
  EXPECT_EQ(fine.substr(fine.find(" | ")), " | ") << fine;
}

}  // namespace
