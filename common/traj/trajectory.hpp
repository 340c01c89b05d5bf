#pragma once
// Piecewise quintic trajectory in D dimensions (D = 3 for an agent, 5 for the DVS: p_W, r, alpha).
//
// Storage, identical to the AgentTrajectory / DvsTrajectory messages:
//   t0_ns        start time, int64 nanoseconds on the mission clock (design.md §5). Integer, so a message
//                round trip is exact and mission-clock magnitudes (~1e18 ns) lose no precision.
//   durations    M piece durations T_i > 0 in seconds.
//   coeffs       (6M x D) matrix; row 6i + k, column d holds c_k of piece i in dimension d, in the
//                natural basis of local time s in [0, T_i):  sigma_i(s) = c_0 + c_1 s + ... + c_5 s^5.
// Evaluation takes t = seconds since t0 (convert an absolute stamp with local_time()); t is clamped
// to [0, duration()], so evaluating past the end holds the final state of the last piece.
#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <utility>

namespace dg::traj {

constexpr int kCoeffs = 6;  // coefficients per piece and dimension (degree 5, MINCO s = 3)

namespace detail {
inline constexpr double kFalling[kCoeffs][kCoeffs] = {  // k! / (k - order)!
    {1, 1, 1, 1, 1, 1},   {0, 1, 2, 3, 4, 5},    {0, 0, 2, 6, 12, 20},
    {0, 0, 0, 6, 24, 60}, {0, 0, 0, 0, 24, 120}, {0, 0, 0, 0, 0, 120}};
}  // namespace detail

// beta^(order)(s): the order-th derivative of the natural basis [1, s, ..., s^5] at s. Inline: it
// is in the inner loop of MINCO and of the penalty integration. Throws unless 0 <= order <= 5.
inline Eigen::Matrix<double, kCoeffs, 1> basis(double s, int order) {
  if (order < 0 || order >= kCoeffs) throw std::invalid_argument("basis: derivative order must be in [0, 5]");
  Eigen::Matrix<double, kCoeffs, 1> b = Eigen::Matrix<double, kCoeffs, 1>::Zero();
  double power = 1.0;  // s^(k - order)
  for (int k = order; k < kCoeffs; ++k, power *= s) b(k) = detail::kFalling[order][k] * power;
  return b;
}

// Every order at once: column r is basis(s, r), to the last bit (s^j by the same products), from
// one set of powers of s. For loops that need several orders at one s.
inline Eigen::Matrix<double, kCoeffs, kCoeffs> basis_all(double s) {
  double power[kCoeffs] = {1.0};
  for (int j = 1; j < kCoeffs; ++j) power[j] = power[j - 1] * s;
  Eigen::Matrix<double, kCoeffs, kCoeffs> b;
  for (int order = 0; order < kCoeffs; ++order)
    for (int k = 0; k < kCoeffs; ++k) b(k, order) = k < order ? 0.0 : detail::kFalling[order][k] * power[k - order];
  return b;
}

class Trajectory {
 public:
  Trajectory() = default;  // empty: no pieces
  // Throws std::invalid_argument unless durations are positive and finite, coeffs is finite and has
  // 6 * durations.size() rows and at least one column.
  Trajectory(std::int64_t t0_ns, Eigen::VectorXd durations, Eigen::MatrixXd coeffs);

  bool empty() const { return durations_.size() == 0; }
  int dim() const { return static_cast<int>(coeffs_.cols()); }
  int pieces() const { return static_cast<int>(durations_.size()); }
  std::int64_t t0_ns() const { return t0_ns_; }
  const Eigen::VectorXd& durations() const { return durations_; }
  const Eigen::MatrixXd& coeffs() const { return coeffs_; }
  double duration() const { return total_; }  // T_Sigma, seconds
  // Seconds from t0 to the absolute stamp t_ns (the integer difference is taken first).
  double local_time(std::int64_t t_ns) const { return 1e-9 * static_cast<double>(t_ns - t0_ns_); }

  // Piece index i and local time s within it for t seconds since t0 (clamped).
  std::pair<int, double> locate(double t) const;
  // order-th derivative (0 = position ... 5) at t seconds since t0. Throws on an empty trajectory.
  Eigen::VectorXd derivative(double t, int order) const;
  Eigen::VectorXd position(double t) const { return derivative(t, 0); }
  Eigen::VectorXd velocity(double t) const { return derivative(t, 1); }
  Eigen::VectorXd acceleration(double t) const { return derivative(t, 2); }
  Eigen::VectorXd jerk(double t) const { return derivative(t, 3); }
  // D x n: the order-th derivative at n >= 2 evenly spaced times from 0 to duration(), ends included.
  Eigen::MatrixXd sample(int n, int order = 0) const;

 private:
  std::int64_t t0_ns_ = 0;
  Eigen::VectorXd durations_;
  Eigen::MatrixXd coeffs_;
  double total_ = 0.0;
};

}  // namespace dg::traj
