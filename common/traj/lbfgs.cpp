#include "traj/lbfgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace dg::traj {

const char* to_string(LbfgsStatus status) {
  switch (status) {
    case LbfgsStatus::Converged:
      return "converged";
    case LbfgsStatus::ConvergedDelta:
      return "converged (relative decrease)";
    case LbfgsStatus::MaxIterations:
      return "max iterations";
    case LbfgsStatus::LineSearchFailed:
      return "line search failed";
    case LbfgsStatus::NaN:
      return "NaN";
  }
  return "?";
}

namespace {

void check(const LbfgsParams& p) {
  const bool ok = p.memory >= 1 && p.g_epsilon >= 0.0 && p.past >= 0 && p.delta >= 0.0 && p.max_iterations >= 1 &&
                  p.max_linesearch >= 1 && 0.0 < p.c1 && p.c1 < p.c2 && p.c2 < 1.0 && p.cautious >= 0.0 &&
                  p.cost_noise >= 0.0 && 0.0 < p.min_step && p.min_step < p.max_step;
  if (!ok)
    throw std::invalid_argument(
        "LbfgsParams: need memory, max_iterations, max_linesearch >= 1; g_epsilon, delta, past, cautious >= 0; "
        "0 < c1 < c2 < 1; cost_noise >= 0; 0 < min_step < max_step");
}

// Armijo, or near a minimum where cost differences drown in rounding (|ft - fx| <= cost_noise |fx|),
// its gradient form g_t'd <= (2 c1 - 1) g'd [Hager & Zhang 2005], which is exact on a quadratic
// model and still measurable there. Without it the search fails at the last few digits.
bool sufficient_decrease(double fx, double dg0, double step, double ft, double dgt, const LbfgsParams& p) {
  return ft <= fx + p.c1 * step * dg0 || (ft <= fx + p.cost_noise * std::abs(fx) && dgt <= (2.0 * p.c1 - 1.0) * dg0);
}

// Lewis-Overton weak-Wolfe search along d from (x, f, g) with dg0 = g'd < 0. On success the accepted
// point is in (xt, ft, gt) and step holds its step length.
bool line_search(const LbfgsObjective& f, const Eigen::VectorXd& x, double fx, double dg0, const Eigen::VectorXd& d,
                 double& step, Eigen::VectorXd& xt, double& ft, Eigen::VectorXd& gt, int& evaluations,
                 const LbfgsParams& p) {
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < p.max_linesearch; ++k) {
    xt = x + step * d;
    ft = f(xt, gt);
    ++evaluations;
    const double dgt = gt.dot(d);  // not finite iff gt is not
    if (!std::isfinite(ft) || !std::isfinite(dgt) || !sufficient_decrease(fx, dg0, step, ft, dgt, p))
      hi = step;  // too long, or out of the domain
    else if (dgt < p.c2 * dg0)
      lo = step;  // still descending steeply: too short
    else
      return true;
    step = std::isinf(hi) ? 2.0 * step : 0.5 * (lo + hi);
    if (step < p.min_step || step > p.max_step) return false;
  }
  return false;
}

}  // namespace

LbfgsResult minimize(const LbfgsObjective& f, Eigen::VectorXd& x, const LbfgsParams& p) {
  check(p);
  const Eigen::Index n = x.size();
  if (n == 0) throw std::invalid_argument("minimize: empty decision vector");
  const int m = p.memory;

  Eigen::VectorXd g(n), xt(n), gt(n), d(n);
  double fx = f(x, g);
  LbfgsResult result{LbfgsStatus::NaN, 0, 1, fx};
  if (!std::isfinite(fx) || !g.allFinite()) return result;

  auto converged = [&] {
    return g.lpNorm<Eigen::Infinity>() <= p.g_epsilon * std::max(1.0, x.lpNorm<Eigen::Infinity>());
  };
  if (converged()) {
    result.status = LbfgsStatus::Converged;
    return result;
  }

  Eigen::MatrixXd S(n, m), Y(n, m);  // correction pairs, ring buffer
  std::vector<double> rho(m), alpha(m), past_f(std::max(p.past, 1), fx);
  int stored = 0, newest = -1;
  double gamma = 1.0;  // s'y / y'y of the newest pair: scale of the initial inverse Hessian

  double step = 1.0;
  auto steepest_descent = [&] {  // without curvature information the step is scaled to length 1
    d = -g;
    step = std::min(1.0 / d.norm(), p.max_step);
  };
  steepest_descent();
  for (int k = 1;; ++k) {
    const double dg0 = g.dot(d);
    double ft = 0.0;
    if (!line_search(f, x, fx, dg0, d, step, xt, ft, gt, result.evaluations, p)) {
      result.status = LbfgsStatus::LineSearchFailed;
      return result;
    }
    x.swap(xt);  // xt, gt now hold the previous iterate
    g.swap(gt);
    fx = ft;
    result.iterations = k;
    result.cost = fx;

    if (converged()) {
      result.status = LbfgsStatus::Converged;
      return result;
    }
    if (p.past > 0 && k >= p.past && past_f[k % p.past] - fx <= p.delta * std::abs(fx)) {
      result.status = LbfgsStatus::ConvergedDelta;
      return result;
    }
    if (p.past > 0) past_f[k % p.past] = fx;
    if (k >= p.max_iterations) {
      result.status = LbfgsStatus::MaxIterations;
      return result;
    }

    xt = x - xt;  // s
    gt = g - gt;  // y
    const double sy = xt.dot(gt);
    if (sy > p.cautious * g.norm() * xt.squaredNorm()) {
      newest = (newest + 1) % m;
      S.col(newest) = xt;
      Y.col(newest) = gt;
      rho[newest] = 1.0 / sy;
      gamma = sy / gt.squaredNorm();
      stored = std::min(stored + 1, m);
    }

    // Two-loop recursion: d = -H g.
    d = -g;
    for (int j = 0; j < stored; ++j) {
      const int c = (newest - j + m) % m;
      alpha[c] = rho[c] * S.col(c).dot(d);
      d -= alpha[c] * Y.col(c);
    }
    d *= gamma;
    for (int j = stored - 1; j >= 0; --j) {
      const int c = (newest - j + m) % m;
      const double beta = rho[c] * Y.col(c).dot(d);
      d += (alpha[c] - beta) * S.col(c);
    }
    step = 1.0;
    if (stored == 0 || !(d.dot(g) < 0.0)) {  // no curvature information yet, or rounding broke descent
      stored = 0;
      gamma = 1.0;
      steepest_descent();
    }
  }
}

}  // namespace dg::traj
