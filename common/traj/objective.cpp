#include "traj/objective.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "traj/time_map.hpp"

namespace dg::traj {

template <int Dim>
MincoObjectiveN<Dim>::MincoObjectiveN(const Eigen::Ref<const Eigen::MatrixXd>& head,
                                      const Eigen::Ref<const Eigen::MatrixXd>& tail, int pieces, double time_weight,
                                      SampledPenalty penalty, double sample_t0)
    : minco_(head, tail, pieces), time_weight_(time_weight), penalty_(std::move(penalty)), sample_t0_(sample_t0) {
  if (!(time_weight >= 0.0) || !std::isfinite(time_weight))
    throw std::invalid_argument("MincoObjective: time_weight must be finite and >= 0");
  if (!std::isfinite(sample_t0)) throw std::invalid_argument("MincoObjective: sample_t0 must be finite");
  T_.resize(pieces);
  gT_.resize(pieces);
  gc_.resize(kCoeffs * pieces, dim());
}

template <int Dim>
void MincoObjectiveN<Dim>::check_size(const Eigen::VectorXd& x) const {
  if (x.size() != size())
    throw std::invalid_argument("MincoObjective: decision vector has " + std::to_string(x.size()) +
                                " entries, expected D*(M-1) + M = " + std::to_string(size()));
}

template <int Dim>
double MincoObjectiveN<Dim>::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  check_size(x);
  const int D = dim(), M = pieces();
  const Eigen::Index nq = static_cast<Eigen::Index>(D) * (M - 1);
  const auto tau = x.tail(M);
  g.resize(size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!x.allFinite()) return kNaN;
  for (int i = 0; i < M; ++i) T_(i) = time_from_tau(tau(i));
  if (!(T_.array() > 0.0).all() || !T_.allFinite()) return kNaN;
  try {
    minco_.set_parameters(Eigen::Map<const Eigen::MatrixXd>(x.data(), D, M - 1), T_);
  } catch (const std::runtime_error&) {  // numerically singular: durations far out of range
    return kNaN;
  }

  gc_.setZero();
  gT_.setZero();
  parts_.energy = minco_.energy();
  minco_.add_energy_grad(gc_, gT_);
  parts_.time = time_weight_ * T_.sum();
  gT_.array() += time_weight_;
  parts_.penalty = penalty_.accumulate(minco_.coeffs(), T_, sample_t0_, gc_, gT_);
  minco_.propagate_grad(gc_, gT_, gq_, gT_total_);

  Eigen::Map<Eigen::MatrixXd>(g.data(), D, M - 1) = gq_;
  for (int i = 0; i < M; ++i) g(nq + i) = gT_total_(i) * time_from_tau_grad(tau(i));
  return parts_.energy + parts_.time + parts_.penalty;
}

template <int Dim>
Eigen::VectorXd MincoObjectiveN<Dim>::pack(const Eigen::MatrixXd& q, const Eigen::VectorXd& T) const {
  const int D = dim(), M = pieces();
  if (q.rows() != D || q.cols() != M - 1 || T.size() != M)
    throw std::invalid_argument("MincoObjective::pack: expected q " + std::to_string(D) + "x" + std::to_string(M - 1) +
                                " and " + std::to_string(M) + " durations");
  Eigen::VectorXd x(size());
  Eigen::Map<Eigen::MatrixXd>(x.data(), D, M - 1) = q;
  for (int i = 0; i < M; ++i) x(static_cast<Eigen::Index>(D) * (M - 1) + i) = tau_from_time(T(i));
  return x;
}

template <int Dim>
Eigen::MatrixXd MincoObjectiveN<Dim>::waypoints(const Eigen::VectorXd& x) const {
  check_size(x);
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), dim(), pieces() - 1);
}

template <int Dim>
Eigen::VectorXd MincoObjectiveN<Dim>::durations(const Eigen::VectorXd& x) const {
  check_size(x);
  return x.tail(pieces()).unaryExpr([](double tau) { return time_from_tau(tau); });
}

template <int Dim>
Trajectory MincoObjectiveN<Dim>::trajectory(const Eigen::VectorXd& x, std::int64_t t0_ns) {
  minco_.set_parameters(waypoints(x), durations(x));
  return minco_.trajectory(t0_ns);
}

template class MincoObjectiveN<Eigen::Dynamic>;
template class MincoObjectiveN<3>;
template class MincoObjectiveN<5>;

}  // namespace dg::traj
