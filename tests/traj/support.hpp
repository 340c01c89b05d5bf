#pragma once
// Shared by the traj tests: random MINCO problems (and the shared finite-difference helpers).
#include <Eigen/Core>

#include <random>

#include "support/gradient.hpp"

namespace dg::traj::test {

struct Problem {
  Eigen::MatrixXd head, tail, q;  // D x 3, D x 3, D x (M-1)
  Eigen::VectorXd T;              // M
};

// Random boundary states, waypoints in [-5, 5] and durations in [t_min, t_max].
inline Problem random_problem(int D, int M, std::mt19937& rng, double t_min = 0.5, double t_max = 2.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), ut(t_min, t_max);
  auto fill = [&](Eigen::Index r, Eigen::Index c, double scale) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return scale * u(rng); }));
  };
  Problem p{fill(D, 3, 2.0), fill(D, 3, 2.0), fill(D, M - 1, 5.0), Eigen::VectorXd(M)};
  for (int i = 0; i < M; ++i) p.T(i) = ut(rng);
  return p;
}

using dg::test::numeric_gradient;
using dg::test::relative_error;

}  // namespace dg::traj::test
