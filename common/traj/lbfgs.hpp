#pragma once
// Limited-memory BFGS [Nocedal 1980; Liu & Nocedal 1989] for the trajectory objectives:
// - two-loop recursion over the last `memory` pairs, initial Hessian scaled by s'y / y'y;
// - Lewis-Overton weak-Wolfe line search (bisection on a failed Armijo condition, doubling or
//   bisection on a failed curvature condition), which terminates on piecewise-smooth costs such as
//   penalties that switch on and off, where interpolating line searches can stall; within rounding
//   of the minimum the Armijo test takes its gradient form (Hager-Zhang approximate Wolfe);
// - cautious update [Li & Fukushima 2001]: a pair is kept only if s'y > cautious * |g| * |s|^2, so
//   the inverse-Hessian model stays positive definite on nonconvex costs.
#include <Eigen/Core>

#include <functional>

namespace dg::traj {

enum class LbfgsStatus {
  Converged,         // |g|_inf <= g_epsilon * max(1, |x|_inf)
  ConvergedDelta,    // f_{k-past} - f_k <= delta * |f_k|
  MaxIterations,     // stopped after max_iterations steps
  LineSearchFailed,  // no step satisfied the weak Wolfe conditions (x is the last accepted iterate)
  NaN,               // non-finite cost or gradient at the start point
};
const char* to_string(LbfgsStatus status);

struct LbfgsParams {
  int memory = 8;           // m, stored correction pairs
  double g_epsilon = 1e-6;  // relative gradient-norm tolerance (0 disables)
  int past = 3;             // distance for the relative-decrease test (0 disables)
  double delta = 1e-6;      // relative-decrease tolerance
  int max_iterations = 1000;
  int max_linesearch = 60;    // cost evaluations per line search
  double c1 = 1e-4;           // Armijo (sufficient decrease)
  double c2 = 0.9;            // weak Wolfe curvature, c1 < c2 < 1
  double cautious = 1e-6;     // Li-Fukushima threshold
  double cost_noise = 1e-10;  // relative cost change below which rounding hides Armijo (0: never)
  double min_step = 1e-20, max_step = 1e20;
};

struct LbfgsResult {
  LbfgsStatus status;
  int iterations;   // accepted steps
  int evaluations;  // calls of the objective
  double cost;      // f(x) at the returned x
};

// Cost at x; writes the gradient into g (already sized like x). A non-finite cost at a trial point
// makes the line search shorten the step.
using LbfgsObjective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& g)>;

// Minimizes f from x; on return x is the last accepted iterate. Throws std::invalid_argument on
// inconsistent params or an empty x; if f throws, x is left at the last accepted iterate.
LbfgsResult minimize(const LbfgsObjective& f, Eigen::VectorXd& x, const LbfgsParams& params = {});

}  // namespace dg::traj
