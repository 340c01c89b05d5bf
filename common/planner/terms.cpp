#include "planner/terms.hpp"

#include "formation/dvs.hpp"
#include "planner/swarm_index.hpp"
#include "util/clock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace dg::planner {

namespace {

void require_positive(double value, const char* what) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(what) + " must be positive and finite");
}

void require_3d(const traj::Trajectory& traj) {
  if (traj.empty() || traj.dim() != 3) throw std::invalid_argument("planner: expected a non-empty 3-D trajectory");
}

}  // namespace

Motion motion(const traj::Trajectory& traj, double t) {
  require_3d(traj);
  const auto [i, s] = traj.locate(t);
  const auto c = traj.coeffs().middleRows<traj::kCoeffs>(traj::kCoeffs * i);
  Motion m;
  m.p.noalias() = c.transpose() * traj::basis(s, 0);
  if (t < 0.0) {
    m.v.setZero();
  } else {
    m.v.noalias() = c.transpose() * traj::basis(s, 1);
    if (t > traj.duration()) m.p += (t - traj.duration()) * m.v;
  }
  return m;
}

double speed_bound(const traj::Trajectory& traj) {
  // |v| <= sum_k k |c_k| s^(k-1) on [0, T_i], largest at s = T_i. Past the end the final velocity,
  // before the start rest, both within the bound.
  double bound = 0.0;
  for (int i = 0; i < traj.pieces(); ++i) {
    const auto c = traj.coeffs().middleRows<traj::kCoeffs>(traj::kCoeffs * i);
    const double T = traj.durations()(i);
    double v = 0.0, power = 1.0;
    for (int k = 1; k < traj::kCoeffs; ++k, power *= T) v += k * c.row(k).norm() * power;
    bound = std::max(bound, v);
  }
  return bound;
}

double position_jumps(const traj::Trajectory& x) {
  double sum = 0.0;
  for (int i = 0; i + 1 < x.pieces(); ++i) {
    const auto c = x.coeffs().middleRows<traj::kCoeffs>(traj::kCoeffs * i);
    sum +=
        (c.transpose() * traj::basis(x.durations()(i), 0) - x.coeffs().row(traj::kCoeffs * (i + 1)).transpose()).norm();
  }
  return sum;
}

SlotFunction slot_of(traj::Trajectory traj) {
  require_3d(traj);
  return
      [traj = std::move(traj)](std::int64_t epoch_ns, double t) { return motion(traj, traj.local_time(epoch_ns) + t); };
}

SlotFunction dvs_slot(traj::Trajectory dvs, const Eigen::Vector3d& p_ic, double r0) {
  if (dvs.empty() || dvs.dim() != formation::Dvs::kDim)
    throw std::invalid_argument("dvs_slot: expected a non-empty 5-D DVS trajectory");
  if (!p_ic.allFinite()) throw std::invalid_argument("dvs_slot: non-finite offset");
  require_positive(r0, "dvs_slot: r0");
  return [dvs = std::move(dvs), p_ic, r0](std::int64_t epoch_ns, double t) {
    const double u = dvs.local_time(epoch_ns) + t;
    const auto [i, s] = dvs.locate(u);
    const auto c = dvs.coeffs().middleRows<traj::kCoeffs>(traj::kCoeffs * i);
    const formation::Dvs::Vector x = c.transpose() * traj::basis(s, 0);
    formation::Dvs::Vector dx = formation::Dvs::Vector::Zero();
    if (u >= 0.0 && u <= dvs.duration()) dx.noalias() = c.transpose() * traj::basis(s, 1);
    const formation::Dvs state = formation::Dvs::from_vector(x), rate = formation::Dvs::from_vector(dx);
    if (!(state.alpha > 0.0)) return Motion{Eigen::Vector3d::Constant(NAN), Eigen::Vector3d::Constant(NAN)};
    return Motion{state.slot(p_ic, r0), state.slot_velocity(rate, p_ic, r0)};
  };
}

double swarm_distance(const Eigen::Vector3d& d, double downwash) {
  return std::sqrt(d.head<2>().squaredNorm() + std::pow(d.z() / downwash, 2));
}

traj::PenaltyTerm formation_term(SlotFunction slot, std::int64_t t0_ns, double weight, double delta) {
  if (!slot) throw std::invalid_argument("formation_term: empty slot function");
  require_positive(weight, "formation_term: weight");
  require_positive(delta, "formation_term: delta");
  return [slot = std::move(slot), t0_ns, weight, delta](const traj::Sample& s, traj::SampleGrad& g) {
    const Motion f = slot(t0_ns, s.t);
    const Eigen::Vector3d e = s.p - f.p;
    const double root = std::sqrt(1.0 + e.squaredNorm() / (delta * delta));
    const Eigen::Vector3d de = (2.0 * weight / root) * e;  // dP/de
    g.p += de;
    g.t -= de.dot(f.v);
    return 2.0 * weight * delta * delta * (root - 1.0);
  };
}

traj::PenaltyTerm obstacle_term(DistanceFunction distance, double clearance, double weight) {
  if (!distance) throw std::invalid_argument("obstacle_term: empty distance function");
  require_positive(clearance, "obstacle_term: clearance");
  require_positive(weight, "obstacle_term: weight");
  return [distance = std::move(distance), clearance, weight](const traj::Sample& s, traj::SampleGrad& g) {
    Eigen::Vector3d gradient;
    const traj::Penalty1D pen = traj::cubic_penalty(clearance - distance(s.p, &gradient));
    if (pen.value == 0.0) return 0.0;
    g.p -= (weight * pen.slope) * gradient;
    return weight * pen.value;
  };
}

traj::PenaltyTerm swarm_term(const SwarmIndex& others, int self, std::int64_t t0_ns, double clearance, double downwash,
                             double weight, std::uint64_t* evaluations) {
  require_positive(clearance, "swarm_term: clearance");
  require_positive(weight, "swarm_term: weight");
  if (!(downwash >= 1.0) || !std::isfinite(downwash)) throw std::invalid_argument("swarm_term: downwash must be >= 1");
  const Eigen::Vector3d E2(1.0, 1.0, 1.0 / (downwash * downwash));  // E^2
  const double c2 = clearance * clearance;
  // After the first samples a sample allocates nothing: near keeps its capacity.
  return [&others, self, t0_ns, clearance, E2, c2, weight, evaluations, near = std::vector<int>()](
             const traj::Sample& s, traj::SampleGrad& g) mutable {
    others.near(s.p.head<2>(), clearance, t0_ns + util::to_ns(s.t), self, near);
    if (evaluations) *evaluations += near.size();
    double density = 0.0;
    for (const int id : near) {
      const traj::Trajectory& other = others.plan(id);
      const Motion o = motion(other, other.local_time(t0_ns) + s.t);
      const Eigen::Vector3d d = s.p - o.p, E2d = E2.cwiseProduct(d);
      const traj::Penalty1D pen = traj::cubic_penalty(c2 - d.dot(E2d));
      if (pen.value == 0.0) continue;
      density += weight * pen.value;
      g.p -= (2.0 * weight * pen.slope) * E2d;
      g.t += 2.0 * weight * pen.slope * E2d.dot(o.v);
    }
    return density;
  };
}

}  // namespace dg::planner
