#include "traj/trajectory.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dg::traj {

Trajectory::Trajectory(std::int64_t t0_ns, Eigen::VectorXd durations, Eigen::MatrixXd coeffs)
    : t0_ns_(t0_ns), durations_(std::move(durations)), coeffs_(std::move(coeffs)) {
  if (durations_.size() == 0) throw std::invalid_argument("Trajectory: no pieces");
  if (coeffs_.rows() != kCoeffs * durations_.size() || coeffs_.cols() < 1)
    throw std::invalid_argument("Trajectory: coeffs is " + std::to_string(coeffs_.rows()) + "x" +
                                std::to_string(coeffs_.cols()) + ", expected " +
                                std::to_string(kCoeffs * durations_.size()) + " rows (6 per piece) and >= 1 column");
  if (!(durations_.array() > 0.0).all() || !durations_.allFinite())
    throw std::invalid_argument("Trajectory: piece durations must be positive and finite");
  if (!coeffs_.allFinite()) throw std::invalid_argument("Trajectory: coefficients must be finite");
  total_ = durations_.sum();
}

std::pair<int, double> Trajectory::locate(double t) const {
  if (empty()) throw std::logic_error("Trajectory: evaluating an empty trajectory");
  double s = std::clamp(t, 0.0, total_);
  int i = 0;
  while (i + 1 < pieces() && s > durations_(i)) s -= durations_(i++);
  return {i, std::min(s, durations_(i))};
}

Eigen::VectorXd Trajectory::derivative(double t, int order) const {
  const auto [i, s] = locate(t);
  return coeffs_.middleRows<kCoeffs>(kCoeffs * i).transpose() * basis(s, order);
}

Eigen::MatrixXd Trajectory::sample(int n, int order) const {
  if (n < 2) throw std::invalid_argument("Trajectory::sample: need n >= 2 samples");
  Eigen::MatrixXd out(dim(), n);
  for (int k = 0; k < n; ++k) out.col(k) = derivative(total_ * k / (n - 1), order);
  return out;
}

}  // namespace dg::traj
