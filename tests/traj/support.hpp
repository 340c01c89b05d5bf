#pragma once
// Shared by the traj tests: random MINCO problems and finite-difference gradients.
#include <Eigen/Core>

#include <algorithm>
#include <random>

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

// Fourth-order central differences of f at x with step h: truncation O(h^4), so h = 1e-4 resolves
// gradients to ~1e-10 relative on smooth costs.
template <class F>
Eigen::VectorXd numeric_gradient(F&& f, Eigen::VectorXd x, double h = 1e-4) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double xi = x(i);
    auto at = [&](double dx) {
      x(i) = xi + dx;
      return f(x);
    };
    g(i) = (8.0 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12.0 * h);
    x(i) = xi;
  }
  return g;
}

inline double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max({a.norm(), b.norm(), 1e-300});
}

}  // namespace dg::traj::test
