// dg-bench laplacian: time of one sample of the SF baseline's graph-Laplacian formation cost, the
// penalty term as the planner calls it, against the number of drones (issue 34). The work is O(n^2);
// with fresh n x n matrices per sample the time grew far faster above ~50 drones, as glibc handed the
// freed heap top back to the kernel and every sample page-faulted it in again.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "output.hpp"
#include "timing.hpp"

#include <cstdio>
#include <random>
#include <vector>

#include "planner/laplacian.hpp"
#include "traj/minco.hpp"

namespace {

constexpr double kTargetGrowth = 4.0;  // per call, n = 100 over n = 50: no worse than the n^2 of the work

// n drones at random places, the others flying random 3-piece plans; one sample of drone 0.
double time_laplacian_us(int n, int repeats) {
  std::mt19937 rng(n);
  std::uniform_real_distribution<double> u(-3.0, 3.0), ut(0.5, 2.0);
  const Eigen::Vector3d self(u(rng), u(rng), u(rng));
  std::vector<Eigen::Vector3d> offsets(n);
  for (Eigen::Vector3d& x : offsets) x = Eigen::Vector3d(u(rng), u(rng), u(rng));
  const Eigen::MatrixXd desired = dg::planner::normalized_laplacian(offsets);
  std::vector<dg::traj::Trajectory> others;
  for (int k = 1; k < n; ++k) {
    dg::traj::Minco minco(Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); }),
                          Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); }), 3);
    minco.set_parameters(Eigen::MatrixXd::NullaryExpr(3, 2, [&] { return u(rng); }),
                         Eigen::VectorXd::NullaryExpr(3, [&] { return ut(rng); }));
    others.push_back(minco.trajectory(0));
  }
  const dg::traj::PenaltyTerm term = dg::planner::laplacian_formation_term(others, desired, 0, 0, 1.0);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  Eigen::Vector3d gp = zero, gv = zero, ga = zero, gj = zero;
  double t = 0.0;
  return bench::median_us(
      [&] {
        t = t < 5.0 ? t + 0.01 : 0.0;  // the samples of a plan
        const dg::traj::Sample sample{t, 0, 0, self, zero, zero, zero};
        dg::traj::SampleGrad g{gp, gv, ga, gj, 0.0};
        term(sample, g);
      },
      repeats);
}

}  // namespace

int bench_laplacian(int argc, char** argv) {
  CLI::App app{"SF baseline: graph-Laplacian formation cost per sample against the number of drones (issue 34)"};
  std::string json_path;
  int repeats = 31;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--repeats", repeats, "repeats per measurement (median is reported)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  nlohmann::json out;
  std::printf("SF Laplacian formation cost: one sample of the penalty term, us (median of %d)\n", repeats);
  std::printf("%6s %10s\n", "drones", "us");
  double us50 = 0.0, us100 = 0.0;
  for (int n : {40, 50, 60, 100}) {
    const double us = time_laplacian_us(n, repeats);
    std::printf("%6d %10.2f\n", n, us);
    out["laplacian"].push_back({{"drones", n}, {"us", us}});
    if (n == 50) us50 = us;
    if (n == 100) us100 = us;
  }
  const double growth = us100 / us50;
  std::printf("n = 100 over n = 50: %.2fx   target <= %.0fx: %s\n", growth, kTargetGrowth,
              verdict(growth <= kTargetGrowth));
  out["targets"] = {{"growth_100_50", growth}, {"growth_max", kTargetGrowth}, {"growth_met", growth <= kTargetGrowth}};
  return write_json(json_path, out, "laplacian");
}
