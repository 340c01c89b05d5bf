// dg-bench minco: MINCO solve + gradient time against the number of pieces, fixed-size against
// any-dimension (issues 4 and 34), and one L-BFGS solve of a small planning problem. Times are
// medians over repeats of a steady_clock loop.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "output.hpp"
#include "timing.hpp"

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "traj/lbfgs.hpp"
#include "traj/minco.hpp"
#include "traj/objective.hpp"
#include "traj/penalty.hpp"
#include "util/process.hpp"

namespace {

using bench::calls_per_repeat;
using bench::mean_us;
using bench::median;
using bench::median_us;
constexpr double kTargetM10Us = 20.0;  // M = 10 solve + gradient
constexpr double kTargetGrowth = 1.5;  // per-piece cost, M = 500 over M = 10
// Issue 34: the fixed-size MINCO over the any-dimension one, D = 3, at 10 and 50 pieces.
constexpr double kTargetSolve = 1.6, kTargetPropagate = 2.8, kTargetTotal = 2.1;

struct Pair {  // ns per call of the fixed-size and the any-dimension version
  double fixed, any;
  double ratio() const { return any / fixed; }
};

// Both medians as median_us, in ns, with the two versions' loops alternating within each repeat: a
// change of the machine's load then hits both, and the ratio stays fair.
template <class F, class G>
Pair median_pair_ns(F&& fixed, G&& any, int repeats) {
  const int calls_fixed = calls_per_repeat(fixed), calls_any = calls_per_repeat(any);
  std::vector<double> ns_fixed(repeats), ns_any(repeats);
  for (int r = 0; r < repeats; ++r) {
    ns_fixed[r] = 1e3 * mean_us(fixed, calls_fixed);
    ns_any[r] = 1e3 * mean_us(any, calls_any);
  }
  return {median(ns_fixed), median(ns_any)};
}

// A random problem of D dimensions and M pieces, solved by MincoN<Dim>: the calls whose time is
// measured. (They go into the dg_traj library, so the compiler cannot drop them.)
template <int Dim>
struct MincoCase {
  using Minco = dg::traj::MincoN<Dim>;
  MincoCase(int D, int M) {
    std::mt19937 rng(M + 1000 * D);
    std::uniform_real_distribution<double> u(-1.0, 1.0), ut(0.5, 2.0);
    const Eigen::MatrixXd head = Eigen::MatrixXd::NullaryExpr(D, 3, [&] { return u(rng); });
    const Eigen::MatrixXd tail = Eigen::MatrixXd::NullaryExpr(D, 3, [&] { return u(rng); });
    q = Eigen::MatrixXd::NullaryExpr(D, M - 1, [&] { return 5.0 * u(rng); });
    T = Eigen::VectorXd::NullaryExpr(M, [&] { return ut(rng); });
    minco.set_conditions(head, tail, M);
    gc.resize(6 * M, D);
    gT.resize(M);
    solve_energy_grad();
  }
  void solve() { minco.set_parameters(q, T); }
  // From the partial gradients of the last solve_energy_grad().
  void propagate() { minco.propagate_grad(gc, gT, gq, gT_total); }
  void solve_energy_grad() {
    solve();
    gc.setZero();
    gT.setZero();
    minco.energy();
    minco.add_energy_grad(gc, gT);
    propagate();
  }

  Minco minco;
  Eigen::MatrixXd q;
  Eigen::VectorXd T, gT, gT_total;
  typename Minco::Coeffs gc;
  typename Minco::Waypoints gq;
};

struct MincoRow {
  int dim, pieces;
  Pair solve, propagate, total;
};

// MincoN<D> against Minco (D at run time) on the same problem.
template <int D>
MincoRow compare_minco(int M, int repeats) {
  MincoCase<D> fixed(D, M);
  MincoCase<Eigen::Dynamic> any(D, M);
  MincoRow row{D, M, {}, {}, {}};
  row.solve = median_pair_ns([&] { fixed.solve(); }, [&] { any.solve(); }, repeats);
  row.propagate = median_pair_ns([&] { fixed.propagate(); }, [&] { any.propagate(); }, repeats);
  row.total = median_pair_ns([&] { fixed.solve_energy_grad(); }, [&] { any.solve_energy_grad(); }, repeats);
  return row;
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
  dg::traj::MincoObjectiveN<3> f(head, tail, M, 20.0,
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

nlohmann::json to_json(const Pair& p) { return {{"fixed_ns", p.fixed}, {"any_ns", p.any}, {"ratio", p.ratio()}}; }

void print(const Pair& p) { std::printf(" %9.0f %9.0f %6.2fx |", p.fixed, p.any, p.ratio()); }

}  // namespace

int bench_minco(int argc, char** argv) {
  CLI::App app{"MINCO solve + gradient and L-BFGS timings (issues 4 and 34)"};
  std::string json_path;
  int repeats = 101;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--repeats", repeats, "repeats per measurement (median is reported)")->check(CLI::PositiveNumber);
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;

  nlohmann::json out;
  std::printf(
      "MINCO s = 3: the fixed-size MincoN<D> against the any-dimension Minco (D at run time) on the same\n"
      "problem, ns per call (median of %d repeats, the two alternating); ratio = any / fixed.\n",
      repeats);
  std::printf("%10s | %-27s | %-27s | %s\n", "", "solve (set_parameters)", "propagate_grad",
              "solve + energy + gradients");
  std::printf("%3s %6s |", "D", "pieces");
  for (int k = 0; k < 3; ++k) std::printf(" %9s %9s %7s |", "fixed", "any", "ratio");
  std::printf("\n");
  std::vector<MincoRow> rows;
  for (int M : {5, 10, 50, 100, 500}) rows.push_back(compare_minco<3>(M, repeats));
  for (int M : {5, 10, 50, 100}) rows.push_back(compare_minco<5>(M, repeats));
  bool speedup_met = true;
  double us10 = 0.0, us500 = 0.0;
  for (const MincoRow& row : rows) {
    std::printf("%3d %6d |", row.dim, row.pieces);
    for (const Pair* p : {&row.solve, &row.propagate, &row.total}) print(*p);
    std::printf("\n");
    out["minco"].push_back({{"dim", row.dim},
                            {"pieces", row.pieces},
                            {"solve", to_json(row.solve)},
                            {"propagate", to_json(row.propagate)},
                            {"total", to_json(row.total)}});
    if (row.dim != 3) continue;
    if (row.pieces == 10 || row.pieces == 50)
      speedup_met = speedup_met && row.solve.ratio() >= kTargetSolve && row.propagate.ratio() >= kTargetPropagate &&
                    row.total.ratio() >= kTargetTotal;
    if (row.pieces == 10) us10 = 1e-3 * row.total.fixed;
    if (row.pieces == 500) us500 = 1e-3 * row.total.fixed;
  }
  const double growth = (us500 / 500) / (us10 / 10);
  std::printf("ratio, D = 3 at 10 and 50 pieces: solve >= %.1fx, propagate >= %.1fx, total >= %.1fx: %s\n",
              kTargetSolve, kTargetPropagate, kTargetTotal, verdict(speedup_met));
  std::printf("fixed-size D = 3: total %.2f us at 10 pieces   target <= %.0f us: %s\n", us10, kTargetM10Us,
              verdict(us10 <= kTargetM10Us));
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
  out["targets"] = {{"speedup_solve_min", kTargetSolve},
                    {"speedup_propagate_min", kTargetPropagate},
                    {"speedup_total_min", kTargetTotal},
                    {"speedup_met", speedup_met},
                    {"m10_solve_grad_us", us10},
                    {"m10_solve_grad_us_max", kTargetM10Us},
                    {"m10_met", us10 <= kTargetM10Us},
                    {"per_piece_growth", growth},
                    {"per_piece_growth_max", kTargetGrowth},
                    {"growth_met", growth <= kTargetGrowth}};
  return write_json(json_path, out, "minco");
}
