// dg-bench minco: MINCO solve + gradient time against the number of pieces, and one L-BFGS solve of
// a small planning problem (issue 4). Times are medians over repeats of a steady_clock loop.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "output.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include "traj/lbfgs.hpp"
#include "traj/minco.hpp"
#include "traj/objective.hpp"
#include "traj/penalty.hpp"
#include "util/process.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kTargetM10Us = 20.0;  // M = 10 solve + gradient
constexpr double kTargetGrowth = 1.5;  // per-piece cost, M = 500 over M = 10

// Median over repeats of the mean time of one call of fn, in microseconds. A repeat lasts ~0.2 ms:
// long against the clock resolution, short against a scheduler time slice, so on a loaded machine
// most repeats run undisturbed and the median ignores the others.
template <class F>
double median_us(F&& fn, int repeats) {
  int calls = 1;
  for (auto start = Clock::now(); Clock::now() - start < std::chrono::microseconds(200); ++calls) fn();
  std::vector<double> us(repeats);
  for (double& u : us) {
    const auto start = Clock::now();
    for (int k = 0; k < calls; ++k) fn();
    u = std::chrono::duration<double, std::micro>(Clock::now() - start).count() / calls;
  }
  std::nth_element(us.begin(), us.begin() + repeats / 2, us.end());
  return us[repeats / 2];
}

// set_parameters + energy + its gradient w.r.t. q and T, on a random 3-D problem with M pieces.
// (The calls go into the dg_traj library, so the compiler cannot drop them.)
double minco_solve_grad_us(int M, int repeats) {
  std::mt19937 rng(M);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ut(0.5, 2.0);
  const Eigen::MatrixXd head = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); });
  const Eigen::MatrixXd tail = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); });
  const Eigen::MatrixXd q = Eigen::MatrixXd::NullaryExpr(3, M - 1, [&] { return 5.0 * u(rng); });
  const Eigen::VectorXd T = Eigen::VectorXd::NullaryExpr(M, [&] { return ut(rng); });
  dg::traj::Minco minco(head, tail, M);
  Eigen::MatrixXd gc(6 * M, 3), gq;
  Eigen::VectorXd gT(M), gT_total;
  return median_us(
      [&] {
        minco.set_parameters(q, T);
        gc.setZero();
        gT.setZero();
        minco.energy();
        minco.add_energy_grad(gc, gT);
        minco.propagate_grad(gc, gT, gq, gT_total);
      },
      repeats);
}

struct LbfgsRun {
  dg::traj::LbfgsResult result;
  double ms, duration, max_speed, max_acc;
};

// Rest to rest over (20, 8, 3) m in 8 pieces, v_max = 3 m/s, a_max = 1.5 m/s^2 (both bind at the
// optimum), time weight 20.
LbfgsRun lbfgs_solve(int repeats) {
  const int M = 8;
  const double v_max = 3.0, a_max = 1.5;
  Eigen::MatrixXd head = Eigen::MatrixXd::Zero(3, 3), tail = Eigen::MatrixXd::Zero(3, 3);
  tail.col(0) << 20.0, 8.0, 3.0;
  dg::traj::MincoObjective f(head, tail, M, 20.0,
                             dg::traj::SampledPenalty(16, {dg::traj::dynamic_limits(v_max, a_max, 1e4, 1e4)}));
  Eigen::MatrixXd q(3, M - 1);
  for (int i = 0; i < M - 1; ++i) q.col(i) = tail.col(0) * (i + 1.0) / M;
  // Durations from the segment length at v_max, as a planner would start.
  const Eigen::VectorXd x0 = f.pack(q, Eigen::VectorXd::Constant(M, tail.col(0).norm() / M / v_max));
  Eigen::VectorXd x;
  LbfgsRun run{};
  const double us = median_us(
      [&] {
        x = x0;
        run.result = dg::traj::minimize(std::ref(f), x);
      },
      repeats);
  run.ms = 1e-3 * us;
  const dg::traj::Trajectory traj = f.trajectory(x, 0);
  run.duration = traj.duration();
  run.max_speed = traj.sample(4000, 1).colwise().norm().maxCoeff();
  run.max_acc = traj.sample(4000, 2).colwise().norm().maxCoeff();
  return run;
}

const char* verdict(bool met) { return met ? "met" : "NOT MET"; }

}  // namespace

int bench_minco(int argc, char** argv) {
  CLI::App app{"MINCO solve + gradient and L-BFGS timings (issue 4)"};
  std::string json_path;
  int repeats = 51;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--repeats", repeats, "repeats per measurement (median is reported)")->check(CLI::PositiveNumber);
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;

  nlohmann::json out;
  double us10 = 0.0, us500 = 0.0;
  std::printf("MINCO s = 3, D = 3: set_parameters + energy + gradient w.r.t. q and T (median of %d)\n", repeats);
  std::printf("%8s %14s %14s\n", "pieces", "solve+grad us", "us per piece");
  for (int M : {5, 10, 50, 100, 500}) {
    const double us = minco_solve_grad_us(M, repeats);
    if (M == 10) us10 = us;
    if (M == 500) us500 = us;
    std::printf("%8d %14.2f %14.3f", M, us, us / M);
    if (M == 10) std::printf("   target <= %.0f us: %s", kTargetM10Us, verdict(us <= kTargetM10Us));
    std::printf("\n");
    out["minco"].push_back({{"pieces", M}, {"solve_grad_us", us}, {"per_piece_us", us / M}});
  }
  const double growth = (us500 / 500) / (us10 / 10);
  std::printf("per-piece cost M = 10 -> 500: %.2fx   target <= %.1fx: %s\n", growth, kTargetGrowth,
              verdict(growth <= kTargetGrowth));

  const int solves = std::max(1, repeats / 3);
  const LbfgsRun run = lbfgs_solve(solves);
  std::printf("\nL-BFGS, 3-D 8-piece minimum jerk + v/a limits (3 m/s, 1.5 m/s^2), median of %d solves:\n", solves);
  std::printf("  status %s, %d iterations, %d evaluations, %.3f ms, cost %.3f\n",
              dg::traj::to_string(run.result.status), run.result.iterations, run.result.evaluations, run.ms,
              run.result.cost);
  std::printf("  flight time %.3f s, max |v| %.3f m/s, max |a| %.3f m/s^2\n", run.duration, run.max_speed, run.max_acc);
  out["lbfgs"] = {{"pieces", 8},
                  {"status", dg::traj::to_string(run.result.status)},
                  {"iterations", run.result.iterations},
                  {"evaluations", run.result.evaluations},
                  {"ms", run.ms},
                  {"cost", run.result.cost},
                  {"duration_s", run.duration},
                  {"max_speed", run.max_speed},
                  {"max_acc", run.max_acc}};
  out["targets"] = {{"m10_solve_grad_us_max", kTargetM10Us},
                    {"m10_met", us10 <= kTargetM10Us},
                    {"per_piece_growth", growth},
                    {"per_piece_growth_max", kTargetGrowth},
                    {"growth_met", growth <= kTargetGrowth}};
  return write_json(json_path, out, "minco");
}
