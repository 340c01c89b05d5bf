#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "params/params.hpp"
#include "sim/vehicle.hpp"

namespace {

using dg::sim::Vehicle;
using dg::sim::VehicleParams;
using dg::traj::Trajectory;
using Eigen::Vector3d;
using Model = VehicleParams::Model;

// A mission-clock-sized start that is no multiple of the integration step.
constexpr std::int64_t kStart = 1'700'000'000'123'456'789;

std::int64_t at(double seconds) { return kStart + std::llround(seconds * 1e9); }

// p = p0 + v s for `duration` seconds from t0_ns.
Trajectory line(std::int64_t t0_ns, const Vector3d& p0, const Vector3d& v, double duration = 20.0) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
  c.row(0) = p0.transpose();
  c.row(1) = v.transpose();
  return Trajectory(t0_ns, Eigen::VectorXd::Constant(1, duration), c);
}

// Three pieces with every coefficient in use, so position, velocity and acceleration all vary.
Trajectory curvy(std::int64_t t0_ns) {
  Eigen::MatrixXd c(18, 3);
  for (int r = 0; r < 18; ++r)
    for (int d = 0; d < 3; ++d) c(r, d) = std::sin(1.0 + r + 7.0 * d) / (1 + r % 6);
  return Trajectory(t0_ns, Eigen::Vector3d(0.7, 1.3, 0.9), c);
}

VehicleParams second_order(double accel_noise = 0.0, std::uint64_t seed = 1) {
  VehicleParams p = dg::params::defaults().vehicle;
  p.model = Model::SecondOrder;
  p.accel_noise = accel_noise;
  p.seed = seed;
  return p;
}

void expect_same(const dg::sim::VehicleState& a, const dg::sim::VehicleState& b) {
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.a, b.a);
}

TEST(Vehicle, IdealHoversWithoutAPlanThenIsThePlanAtAnyTime) {
  const Vector3d hover(1, 2, 1.5);
  Vehicle v(hover, at(0), dg::params::defaults().vehicle);
  v.advance(at(0.5));
  EXPECT_EQ(v.state().p, hover);
  EXPECT_EQ(v.state().v, Vector3d::Zero());
  EXPECT_EQ(v.state().a, Vector3d::Zero());
  EXPECT_EQ(v.time_ns(), at(0.5));

  const Trajectory plan = curvy(at(0.2));
  v.set_plan(plan);
  for (const double s : {0.5, 0.6123456789, 1.0, 2.1, 2.999999999}) {
    v.advance(at(s));
    const double t = plan.local_time(at(s));
    EXPECT_EQ(v.state().p, Vector3d(plan.position(t))) << s;
    EXPECT_EQ(v.state().v, Vector3d(plan.velocity(t))) << s;
    EXPECT_EQ(v.state().a, Vector3d(plan.acceleration(t))) << s;
  }
  v.advance(at(3.5));  // past the end: still at its end point, as an autopilot holds its last setpoint
  EXPECT_EQ(v.state().p, Vector3d(plan.position(plan.duration())));
  EXPECT_EQ(v.state().v, Vector3d::Zero());
  EXPECT_EQ(v.state().a, Vector3d::Zero());
  const Vector3d held = v.state().p;
  v.advance(at(1.0));  // backwards: nothing happens
  EXPECT_EQ(v.state().p, held);
  EXPECT_EQ(v.time_ns(), at(3.5));
}

TEST(Vehicle, APlanTakesOverOnlyAtItsStart) {
  const Vector3d hover(0, 0, 1);
  Vehicle v(hover, at(0), dg::params::defaults().vehicle);
  v.set_plan(line(at(0.5), hover, {1, 0, 0}));  // starts later: hover until then
  v.advance(at(0.4));
  EXPECT_EQ(v.state().p, hover);
  v.advance(at(1.0));
  EXPECT_DOUBLE_EQ(v.state().p.x(), 0.5);

  // Two plans waiting at once: each waits for its start, the earlier one flies in between.
  v.set_plan(line(at(2.0), {0, 1, 1}, {0, 1, 0}));
  v.set_plan(line(at(3.0), {0, 0, 5}, {0, 0, 1}));
  v.advance(at(1.9));
  EXPECT_DOUBLE_EQ(v.state().p.x(), 1.4);
  v.advance(at(2.5));
  EXPECT_DOUBLE_EQ(v.state().p.y(), 1.5);
  v.advance(at(3.5));
  EXPECT_DOUBLE_EQ(v.state().p.z(), 5.5);

  // A plan starting before a waiting one replaces it for good.
  v.set_plan(line(at(5.0), {7, 0, 0}, {0, 0, 0}));
  v.set_plan(line(at(4.0), {8, 0, 0}, {0, 0, 0}));
  v.advance(at(3.9));
  EXPECT_DOUBLE_EQ(v.state().p.z(), 5.9);
  v.advance(at(6.0));
  EXPECT_EQ(v.state().p, Vector3d(8, 0, 0));
}

TEST(Vehicle, SecondOrderSettlesOnAHoverSetpoint) {
  const Vector3d start(0, 0, 1), goal(1, -0.5, 2);
  Vehicle v(start, at(0), second_order());
  v.set_plan(line(at(0), goal, Vector3d::Zero()));
  v.advance(at(0.3));
  EXPECT_GT((v.state().p - start).norm(), 0.1);  // on its way
  EXPECT_GT((v.state().p - goal).norm(), 0.1);
  v.advance(at(3.0));
  EXPECT_LT((v.state().p - goal).norm(), 1e-3);
  EXPECT_LT(v.state().v.norm(), 1e-2);
}

// A plan that ends in motion (its planner fell silent): the loop brings the drone back to the
// end point and holds it there, rather than chasing the final velocity's setpoint ahead of it.
TEST(Vehicle, SecondOrderHoldsAPlansEndPointOnceItIsOver) {
  const Vector3d p0(0, 0, 1), vel(1, 0, 0);
  Vehicle v(p0, at(0), second_order());
  v.set_plan(line(at(0), p0, vel, 1.0));
  v.advance(at(5.0));
  EXPECT_LT((v.state().p - (p0 + vel)).norm(), 1e-3) << v.state().p.transpose();
  EXPECT_LT(v.state().v.norm(), 1e-2);
}

TEST(Vehicle, SecondOrderTracksALineLateByTheLag) {
  const Vector3d p0(0, 0, 1), vel(1, -0.5, 0.2);
  const VehicleParams params = second_order();
  Vehicle v(p0, at(0), params);
  const Trajectory plan = line(at(0), p0, vel);
  v.set_plan(plan);
  for (const double s : {5.0, 5.001, 7.3}) {
    v.advance(at(s));
    const Vector3d delayed = plan.position(plan.local_time(at(s)) - params.lag);
    EXPECT_LT((v.state().p - delayed).norm(), 1e-2) << s;
    const Vector3d behind = Vector3d(plan.position(plan.local_time(at(s)))) - v.state().p;
    EXPECT_NEAR(behind.norm(), vel.norm() * params.lag, 1e-3) << s;
    EXPECT_LT((v.state().v - vel).norm(), 1e-3) << s;
  }
}

TEST(Vehicle, AReferenceStepReachesTheVehicleOnlyAfterTheLag) {
  const Vector3d hover(0, 0, 1);
  const VehicleParams params = second_order();
  Vehicle stepped(hover, at(0), params), twin(hover, at(0), params);
  // Both creep along y; then one is told to jump 0.5 m along x at 1 s.
  for (Vehicle* v : {&stepped, &twin}) v->set_plan(line(at(0), hover, Vector3d(0, 0.2, 0)));
  stepped.set_plan(line(at(1.0), hover + Vector3d(0.5, 0.2, 0), Vector3d::Zero()));
  for (const double s : {0.999, 1.0, 1.0 + params.lag / 2, 1.0 + params.lag - 1e-9}) {
    stepped.advance(at(s));
    twin.advance(at(s));
    expect_same(stepped.state(), twin.state());
  }
  stepped.advance(at(1.0 + params.lag + 0.02));
  EXPECT_GT(stepped.state().p.x() - hover.x(), 1e-4);
  EXPECT_LT(stepped.state().p.x() - hover.x(), 0.25);  // far from there yet
}

TEST(Vehicle, SameSeedSameFlightOtherSeedAnother) {
  const Vector3d hover(0, 0, 1);
  Vehicle a(hover, at(0), second_order(0.5, 7)), b(hover, at(0), second_order(0.5, 7)),
      c(hover, at(0), second_order(0.5, 8));
  for (Vehicle* v : {&a, &b, &c}) {
    v->set_plan(curvy(at(0.1)));
    v->advance(at(1.5));
  }
  expect_same(a.state(), b.state());
  EXPECT_NE(a.state().p, c.state().p);
  EXPECT_LT((a.state().p - c.state().p).norm(), 0.3);  // noise, not a different flight
}

TEST(Vehicle, NoisyHoverSpreadMatchesTheStationaryOneForAnyStep) {
  // x'' + 2 zeta omega x' + omega^2 x = w, w white with density q: stationary per-axis variance
  // q^2 / (4 zeta omega^3) of the position and q^2 / (4 zeta omega) of the velocity.
  const double q = 0.5;
  for (const double step : {0.002, 0.01}) {
    VehicleParams params = second_order(q, 3);
    params.step = step;
    const Vector3d hover(0, 0, 1);
    Vehicle v(hover, at(0), params);
    v.advance(at(2.0));  // forget the start at rest
    double p2 = 0, v2 = 0;
    int n = 0;
    for (int k = 1; k <= 30000; ++k, ++n) {  // 300 s, ~1400 correlation times
      v.advance(at(2.0 + 0.01 * k));
      p2 += (v.state().p - hover).squaredNorm();
      v2 += v.state().v.squaredNorm();
    }
    const double omega = params.omega, zeta = params.zeta;
    const double p_rms = std::sqrt(p2 / (3 * n)), v_rms = std::sqrt(v2 / (3 * n));
    EXPECT_NEAR(p_rms / std::sqrt(q * q / (4 * zeta * omega * omega * omega)), 1.0, 0.1) << step;
    EXPECT_NEAR(v_rms / std::sqrt(q * q / (4 * zeta * omega)), 1.0, 0.1) << step;
  }
}

TEST(Vehicle, HowAdvanceIsChunkedDoesNotMatter) {
  const Vector3d hover(0, 0, 1);
  const VehicleParams params = second_order(0.5, 11);
  Vehicle once(hover, at(0), params), chunked(hover, at(0), params);
  once.set_plan(curvy(at(0.05)));
  chunked.set_plan(curvy(at(0.05)));
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int64_t> chunk(1, 7'000'000);  // 1 ns to 3.5 steps
  std::vector<std::pair<std::int64_t, dg::sim::VehicleState>> visited;
  while (chunked.time_ns() < at(2.0)) {
    chunked.advance(std::min(at(2.0), chunked.time_ns() + chunk(rng)));
    if (visited.size() < 5 && rng() % 50 == 0) visited.emplace_back(chunked.time_ns(), chunked.state());
  }
  once.advance(at(2.0));
  expect_same(once.state(), chunked.state());
  ASSERT_EQ(visited.size(), 5u);
  for (const auto& [t, state] : visited) {  // the states on the way too
    Vehicle direct(hover, at(0), params);
    direct.set_plan(curvy(at(0.05)));
    direct.advance(t);
    expect_same(direct.state(), state);
  }
}

TEST(Vehicle, RejectsBadParametersAndPlans) {
  const Vector3d hover(0, 0, 1);
  EXPECT_THROW(Vehicle(Vector3d(0, NAN, 1), 0, dg::params::defaults().vehicle), std::invalid_argument);
  const auto bad = [&](auto change) {
    VehicleParams p = second_order();
    change(p);
    EXPECT_THROW(Vehicle(hover, 0, p), std::invalid_argument);
  };
  bad([](VehicleParams& p) { p.omega = 0; });
  bad([](VehicleParams& p) { p.omega = INFINITY; });
  bad([](VehicleParams& p) { p.zeta = -0.1; });
  bad([](VehicleParams& p) { p.step = 0; });
  bad([](VehicleParams& p) { p.step = 1e-12; });  // below a nanosecond
  bad([](VehicleParams& p) { p.step = 0.5; });    // omega step = 2.5: diverges
  bad([](VehicleParams& p) { p.lag = -0.01; });
  bad([](VehicleParams& p) { p.lag = NAN; });
  bad([](VehicleParams& p) { p.accel_noise = -1; });
  EXPECT_NO_THROW(Vehicle(hover, 0, second_order()));

  Vehicle v(hover, 0, dg::params::defaults().vehicle);
  EXPECT_THROW(v.set_plan(Trajectory()), std::invalid_argument);
  EXPECT_THROW(v.set_plan(Trajectory(0, Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Zero(6, 5))), std::invalid_argument);
}

}  // namespace
