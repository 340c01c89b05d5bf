#pragma once
// Finite-difference gradients, for every test that checks an analytic gradient (traj, planner,
// guidance).
#include <Eigen/Core>

#include <algorithm>

namespace dg::test {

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

}  // namespace dg::test
