#include "sim/gauss_markov.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "util/seed.hpp"

namespace dg::sim {
namespace {

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return a % b < 0 ? q - 1 : q;
}

}  // namespace

Eigen::Vector3d counter_normals(std::uint64_t seed, std::uint64_t counter) {
  const std::uint64_t s = util::splitmix64(seed + kGolden * counter);
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    // Box–Muller on two uniforms from splitmix64's sequence at s; u1 in (0, 1] keeps the log finite.
    const std::uint64_t a = util::splitmix64(s + kGolden * (2 * i + 1)),
                        b = util::splitmix64(s + kGolden * (2 * i + 2));
    const double u1 = static_cast<double>((a >> 11) + 1) * 0x1.0p-53, u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
    out(i) = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  return out;
}

GaussMarkov::GaussMarkov(double sigma, double tau, std::uint64_t seed) : seed_(seed) {
  if (!std::isfinite(sigma) || sigma < 0.0) throw std::invalid_argument("gauss-markov: sigma must be finite and >= 0");
  if (!std::isfinite(tau) || tau <= 0.0 || tau > 1e9)
    throw std::invalid_argument("gauss-markov: tau must be > 0 and <= 1e9 s");
  step_ns_ = std::llround(tau * 1e9 / kSamplesPerTau);
  if (step_ns_ < 1) throw std::invalid_argument("gauss-markov: tau must be at least 50 ns");
  const double a = std::exp(-1e-9 * static_cast<double>(step_ns_) / tau);
  weights_.resize(kSamplesPerTau * kSpanTaus);
  double w = 1.0, sum2 = 0.0;
  for (double& x : weights_) {
    x = w;
    sum2 += w * w;
    w *= a;
  }
  for (double& x : weights_) x *= sigma / std::sqrt(sum2);
  normals_.resize(weights_.size());
  cache_.fill({std::numeric_limits<std::int64_t>::min(), Eigen::Vector3d::Zero()});
}

std::int64_t GaussMarkov::index(std::int64_t t_ns) const { return floor_div(t_ns, step_ns_); }

Eigen::Vector3d GaussMarkov::value(std::int64_t t_ns) const {
  const std::int64_t k = index(t_ns);
  const double f = static_cast<double>(t_ns - k * step_ns_) / static_cast<double>(step_ns_);
  const Eigen::Vector3d g0 = grid(k), g1 = grid(k + 1);
  return g0 + f * (g1 - g0);
}

Eigen::Vector3d GaussMarkov::rate(std::int64_t t_ns) const {
  const std::int64_t k = index(t_ns);
  return (grid(k + 1) - grid(k)) / (1e-9 * static_cast<double>(step_ns_));
}

Eigen::Vector3d GaussMarkov::grid(std::int64_t k) const {
  const auto w = static_cast<std::int64_t>(weights_.size());
  Cached& c = cache_[static_cast<std::size_t>(k & 3)];
  if (c.k == k) return c.value;
  const auto slot = [&](std::int64_t i) -> Eigen::Vector3d& {
    return normals_[static_cast<std::size_t>(i - floor_div(i, w) * w)];
  };
  // Forward by less than the window: only the new normals. Else (a jump, or back in time) all of them.
  const std::int64_t from = filled_ && k >= last_ && k - last_ < w ? last_ + 1 : k - w + 1;
  for (std::int64_t i = from; i <= k; ++i) slot(i) = counter_normals(seed_, static_cast<std::uint64_t>(i));
  last_ = k;
  filled_ = true;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::int64_t j = 0; j < w; ++j) sum += weights_[static_cast<std::size_t>(j)] * slot(k - j);
  c = {k, sum};
  return sum;
}

}  // namespace dg::sim
