#include "traj/penalty.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "traj/trajectory.hpp"

namespace dg::traj {

Penalty1D smoothed_l1(double x, double mu) {
  if (!(mu > 0.0)) throw std::invalid_argument("smoothed_l1: mu must be positive");
  if (x <= 0.0) return {0.0, 0.0};
  if (x >= mu) return {x - 0.5 * mu, 1.0};
  const double r = x / mu;
  return {x * r * r * (1.0 - 0.5 * r), r * r * (3.0 - 2.0 * r)};
}

PenaltyTerm dynamic_limits(double v_max, double a_max, double w_v, double w_a) {
  if (!(v_max > 0.0) || !(a_max > 0.0) || !(w_v >= 0.0) || !(w_a >= 0.0))
    throw std::invalid_argument("dynamic_limits: limits must be positive and weights non-negative");
  return [=](const Sample& s, SampleGrad& g) {
    const Penalty1D pv = cubic_penalty(s.v.squaredNorm() - v_max * v_max);
    const Penalty1D pa = cubic_penalty(s.a.squaredNorm() - a_max * a_max);
    g.v += (2.0 * w_v * pv.slope) * s.v;
    g.a += (2.0 * w_a * pa.slope) * s.a;
    return w_v * pv.value + w_a * pa.value;
  };
}

SampledPenalty::SampledPenalty(int samples_per_piece, std::vector<PenaltyTerm> terms)
    : K_(samples_per_piece), terms_(std::move(terms)) {
  if (K_ < 1) throw std::invalid_argument("SampledPenalty: samples_per_piece must be >= 1, got " + std::to_string(K_));
  for (const PenaltyTerm& term : terms_)
    if (!term) throw std::invalid_argument("SampledPenalty: empty penalty term");
}

void SampledPenalty::add(PenaltyTerm term) {
  if (!term) throw std::invalid_argument("SampledPenalty: empty penalty term");
  terms_.push_back(std::move(term));
}

double SampledPenalty::accumulate(const Eigen::Ref<const Eigen::MatrixXd>& coeffs, const Eigen::VectorXd& T, double t0,
                                  Eigen::Ref<Eigen::MatrixXd> gc, Eigen::VectorXd& gT) {
  const Eigen::Index M = T.size(), D = coeffs.cols();
  if (coeffs.rows() != kCoeffs * M || gc.rows() != coeffs.rows() || gc.cols() != D || gT.size() != M)
    throw std::invalid_argument("SampledPenalty::accumulate: coeffs and gc must be 6M x D, gT of size M");
  if (terms_.empty()) return 0.0;
  state_.resize(D, 5);
  grad_.resize(D, 4);
  Sample sample{t0, 0, 0, state_.col(0), state_.col(1), state_.col(2), state_.col(3)};
  SampleGrad g{grad_.col(0), grad_.col(1), grad_.col(2), grad_.col(3), 0.0};

  double cost = 0.0, start = t0;
  // A sample of piece i moves with every T_j, j < i, by dt/dT_j = 1. Its dP/dt belongs to all those
  // T_j; instead of an O(M^2) loop, subtract the running sum here and add the grand total below:
  // gT(j) then receives the sum over pieces after j.
  double time_grad_total = 0.0;
  for (Eigen::Index i = 0; i < M; ++i) {
    const auto c = coeffs.middleRows<kCoeffs>(kCoeffs * i);
    auto gc_i = gc.middleRows<kCoeffs>(kCoeffs * i);
    const double step = T(i) / K_;
    for (int k = 0; k <= K_; ++k) {
      const double frac = static_cast<double>(k) / K_, s = frac * T(i);
      const double w = (k == 0 || k == K_) ? 0.5 * step : step;
      const Eigen::Matrix<double, kCoeffs, 5> B = basis_all(s).leftCols<5>();  // columns beta^(r)(s), r = 0..4
      // Per dimension, so every product has fixed sizes (6 x 5, 6 x 4) and is unrolled.
      for (Eigen::Index d = 0; d < D; ++d) state_.row(d).noalias() = c.col(d).transpose() * B;
      grad_.setZero();
      g.t = 0.0;
      sample.t = start + s;
      sample.piece = static_cast<int>(i);
      sample.index = k;
      double density = 0.0;
      for (const PenaltyTerm& term : terms_) density += term(sample, g);
      cost += w * density;
      for (Eigen::Index d = 0; d < D; ++d) gc_i.col(d).noalias() += w * (B.leftCols<4>() * grad_.row(d).transpose());
      // dw/dT_i = w/T_i; ds/dT_i = frac moves the state by its next derivative and the time by frac.
      const double dstate = (grad_.array() * state_.rightCols<4>().array()).sum() + g.t;
      gT(i) += w * (density / T(i) + frac * dstate);
      time_grad_total += w * g.t;
    }
    gT(i) -= time_grad_total;
    start += T(i);
  }
  gT.array() += time_grad_total;
  return cost;
}

}  // namespace dg::traj
