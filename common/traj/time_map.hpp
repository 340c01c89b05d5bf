#pragma once
// Unconstrained tau -> piece duration T > 0, so L-BFGS can optimize durations without bounds:
//   T(tau) = tau^2/2 + tau + 1          for tau > 0
//   T(tau) = 1 / (tau^2/2 - tau + 1)    for tau <= 0
// C^2 at tau = 0 (T = T' = T'' = 1) and strictly increasing. It grows and decays polynomially, not
// exponentially, so one long line-search step in tau cannot blow a duration up or collapse it to a
// denormal the way exp(tau) would.
#include <cmath>
#include <stdexcept>

namespace dg::traj {

inline double time_from_tau(double tau) {
  return tau > 0.0 ? (0.5 * tau + 1.0) * tau + 1.0 : 1.0 / ((0.5 * tau - 1.0) * tau + 1.0);
}

// dT/dtau at tau.
inline double time_from_tau_grad(double tau) {
  if (tau > 0.0) return tau + 1.0;
  const double den = (0.5 * tau - 1.0) * tau + 1.0;
  return (1.0 - tau) / (den * den);
}

// Inverse of time_from_tau; throws std::invalid_argument unless T > 0 and finite.
inline double tau_from_time(double T) {
  if (!(T > 0.0) || !std::isfinite(T))
    throw std::invalid_argument("tau_from_time: duration must be positive and finite");
  return T > 1.0 ? std::sqrt(2.0 * T - 1.0) - 1.0 : 1.0 - std::sqrt(2.0 / T - 1.0);
}

}  // namespace dg::traj
