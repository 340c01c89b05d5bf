#pragma once
// A first-order Gauss–Markov process (a sampled Ornstein–Uhlenbeck process), three independent axes,
// as a function of the seed and absolute mission time alone: the gusts and the localisation drift
// of sim::Vehicle (design.md §4.8).
//
// Why not the recursion x_k+1 = a x_k + sqrt(1 - a^2) sigma n_k: its value at a time depends on when
// it started, and the swarm's shared gust must be the same for every drone, whenever it joined and in
// whichever dg-sim process flies it. So the grid value at index k (grid period tau / kSamplesPerTau in
// mission ns) is a fixed weighted sum of the normals n_k, n_k-1, ... drawn by counter from (seed,
// index): weights a^j, truncated after kSpanTaus correlation times (a^W = e^-5) and scaled so the
// grid values have variance sigma^2 exactly. Between grid points the value is linear in time.
//
// Grid values: variance sigma^2, correlation a^m at m grid steps (e^-lag/tau; the truncation takes
// 1e-4 of it at one tau). The interpolation lowers the variance between grid points by at most
// (1 - a) / 2, 1 % at mid-step, 0.7 % on average over a step.
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace dg::sim {

// Three standard normals drawn by counter: the same for the same (seed, counter), independent
// otherwise.
Eigen::Vector3d counter_normals(std::uint64_t seed, std::uint64_t counter);

class GaussMarkov {
 public:
  static constexpr int kSamplesPerTau = 50, kSpanTaus = 5;

  // sigma >= 0 (m or m/s^2 per axis), tau > 0 s, at least 50 ns (a whole grid step).
  GaussMarkov(double sigma, double tau, std::uint64_t seed);

  Eigen::Vector3d value(std::int64_t t_ns) const;
  Eigen::Vector3d rate(std::int64_t t_ns) const;  // d value / dt, per s

  // Not thread-safe, const or not: the recent grid values are cached, since callers ask in time order.
 private:
  Eigen::Vector3d grid(std::int64_t k) const;
  std::int64_t index(std::int64_t t_ns) const;  // the grid point at or before t_ns

  std::uint64_t seed_;
  std::int64_t step_ns_;
  std::vector<double> weights_;
  // The normals of indices last_ - W + 1 .. last_, the one of index i at i mod W.
  mutable std::vector<Eigen::Vector3d> normals_;
  mutable std::int64_t last_;
  mutable bool filled_ = false;
  struct Cached {
    std::int64_t k;
    Eigen::Vector3d value;
  };
  mutable std::array<Cached, 4> cache_;  // index k at k mod 4
};

}  // namespace dg::sim
