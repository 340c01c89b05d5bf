#pragma once
// Inequality constraints as penalties integrated along the trajectory by sampling [paper III-C/D,
// design.md §4.4–4.5]: each piece i is sampled at s_k = k T_i / K, k = 0..K, and the penalty density
// P is integrated with trapezoid weights w_k = T_i / K (halved at k = 0 and k = K).
//
// A term sees the sample's absolute time t = t0 + T_1 + ... + T_{i-1} + s_k, so it can compare with
// other trajectories or targets at the same instant, and returns the partial derivatives of P with
// respect to p, v, a, j and t. The integrator applies the chain rule through everything that moves
// when the parameters change: the state at the sample, the weight w_k, and the sample time itself
// (which depends on T_i and on every earlier T_j), so gradients w.r.t. the durations are exact.
#include <Eigen/Core>

#include <functional>
#include <vector>

namespace dg::traj {

// The trajectory at one sample.
struct Sample {
  double t;   // absolute time of the sample, seconds on the clock of the t0 given to accumulate()
  int piece;  // i
  int index;  // k: s_k = k T_i / K
  Eigen::Ref<const Eigen::VectorXd> p, v, a, j;
};

// Partial derivatives of a term's density at the sample. Several terms share one SampleGrad, so a
// term adds (+=) to it; the integrator zeroes it before each sample.
struct SampleGrad {
  Eigen::Ref<Eigen::VectorXd> p, v, a, j;
  double t;  // dP/dt at fixed state (nonzero for targets or obstacles that move with time)
};

// Returns the density P >= 0 at the sample and adds its partial derivatives to the SampleGrad.
using PenaltyTerm = std::function<double(const Sample&, SampleGrad&)>;

// Value and slope of a one-dimensional penalty of a violation x (x > 0 means violated).
struct Penalty1D {
  double value, slope;
};
// x^3 for x > 0, else 0 (C^2).
inline Penalty1D cubic_penalty(double x) { return x > 0.0 ? Penalty1D{x * x * x, 3.0 * x * x} : Penalty1D{0.0, 0.0}; }
// Smoothed L1 (C^2): 0 for x <= 0, x - mu/2 for x >= mu, a quartic blend in between. Linear growth
// keeps large violations (e.g. deep inside an obstacle) from dominating the cost. Requires mu > 0.
Penalty1D smoothed_l1(double x, double mu);

// Limits of paper III-D: w_v * cubic(|v|^2 - v_max^2) + w_a * cubic(|a|^2 - a_max^2).
PenaltyTerm dynamic_limits(double v_max, double a_max, double w_v, double w_a);

class SampledPenalty {
 public:
  // samples_per_piece = K >= 1; throws std::invalid_argument otherwise or on an empty term.
  explicit SampledPenalty(int samples_per_piece = 16, std::vector<PenaltyTerm> terms = {});
  void add(PenaltyTerm term);
  int samples_per_piece() const { return K_; }
  bool empty() const { return terms_.empty(); }

  // Integrates the sum of all terms over the trajectory (coeffs 6M x D as in Trajectory, durations
  // T, start at absolute time t0). Returns the cost, adds dcost/dc to gc and the explicit dcost/dT
  // (at fixed c) to gT — ready for MincoN::propagate_grad.
  double accumulate(const Eigen::Ref<const Eigen::MatrixXd>& coeffs, const Eigen::VectorXd& T, double t0,
                    Eigen::Ref<Eigen::MatrixXd> gc, Eigen::VectorXd& gT);

 private:
  int K_;
  std::vector<PenaltyTerm> terms_;
  Eigen::Matrix<double, Eigen::Dynamic, 5> state_;  // D x 5: p, v, a, j, snap at the sample
  Eigen::Matrix<double, Eigen::Dynamic, 4> grad_;   // D x 4: dP/d(p, v, a, j)
};

}  // namespace dg::traj
