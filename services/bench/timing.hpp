#pragma once
// Timing loops of the micro-benchmarks (dg-bench minco, laplacian): the median over repeats of the
// mean time of one call. A repeat lasts ~0.2 ms: long against the clock resolution, short against a
// scheduler time slice, so on a loaded machine most repeats run undisturbed and the median ignores
// the others.
#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

namespace bench {

using Clock = std::chrono::steady_clock;

template <class F>
int calls_per_repeat(F& fn) {
  int calls = 1;
  for (auto start = Clock::now(); Clock::now() - start < std::chrono::microseconds(200); ++calls) fn();
  return calls;
}

template <class F>
double mean_us(F& fn, int calls) {
  const auto start = Clock::now();
  for (int k = 0; k < calls; ++k) fn();
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count() / calls;
}

inline double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Median over repeats of the mean time of one call of fn, in microseconds.
template <class F>
double median_us(F&& fn, int repeats) {
  const int calls = calls_per_repeat(fn);
  std::vector<double> us(repeats);
  for (double& u : us) u = mean_us(fn, calls);
  return median(std::move(us));
}

}  // namespace bench
