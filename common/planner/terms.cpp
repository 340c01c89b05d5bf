#include "planner/terms.hpp"

#include "formation/dvs.hpp"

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

traj::PenaltyTerm swarm_term(std::vector<traj::Trajectory> others, std::int64_t t0_ns, double clearance,
                             double downwash, double weight, std::uint64_t* evaluations) {
  require_positive(clearance, "swarm_term: clearance");
  require_positive(weight, "swarm_term: weight");
  if (!(downwash >= 1.0) || !std::isfinite(downwash)) throw std::invalid_argument("swarm_term: downwash must be >= 1");
  // A cheap exact skip, since most pairs of a formation never come near each other: every kStep
  // seconds of the plan's time the others' horizontal positions are tabulated in a slice sorted by
  // x, and an agent lies within speed_bound * kStep / 2 of its entry nearest in time. Only others
  // whose entry lies within that plus the clearance of the sample horizontally (which the downwash
  // metric never exceeds) can have a penalty; they are summed in their order, so the skip changes
  // no bit of the result. Slices are filled when first needed: a plan samples well under the window.
  // After that first touch a sample allocates nothing (near keeps its capacity).
  constexpr double kStep = 0.05, kWindow = 6.0;  // s
  struct Other {
    traj::Trajectory traj;
    double offset;  // the plan start t0_ns on this trajectory's clock, s
    double reach;   // clearance + speed bound * kStep / 2
  };
  struct Slice {
    bool filled = false;
    std::vector<Eigen::Vector2d> xy;           // of each other at plan time k kStep
    std::vector<std::pair<double, int>> by_x;  // (x, other)
  };
  std::vector<Other> active;
  double max_reach = 0.0;
  for (traj::Trajectory& traj : others) {
    if (traj.empty()) continue;
    require_3d(traj);
    const double offset = traj.local_time(t0_ns), reach = clearance + 0.5 * kStep * speed_bound(traj);
    max_reach = std::max(max_reach, reach);
    active.push_back({std::move(traj), offset, reach});
  }
  std::vector<Slice> slices(static_cast<std::size_t>(kWindow / kStep) + 1);
  const Eigen::Vector3d E2(1.0, 1.0, 1.0 / (downwash * downwash));  // E^2
  const double c2 = clearance * clearance;
  return [active = std::move(active), slices = std::move(slices), near = std::vector<int>(), max_reach, E2, c2, weight,
          evaluations](const traj::Sample& s, traj::SampleGrad& g) mutable {
    near.clear();
    const long k = std::lround(s.t / kStep);
    if (k >= 0 && k < static_cast<long>(slices.size())) {
      Slice& slice = slices[std::size_t(k)];
      if (!slice.filled) {
        slice.xy.reserve(active.size());
        slice.by_x.reserve(active.size());
        for (std::size_t j = 0; j < active.size(); ++j) {
          slice.xy.push_back(motion(active[j].traj, active[j].offset + k * kStep).p.head<2>());
          slice.by_x.emplace_back(slice.xy.back().x(), static_cast<int>(j));
        }
        std::sort(slice.by_x.begin(), slice.by_x.end());
        slice.filled = true;
        if (evaluations) *evaluations += active.size();
      }
      auto it = std::lower_bound(slice.by_x.begin(), slice.by_x.end(), std::make_pair(s.p.x() - max_reach, -1));
      for (; it != slice.by_x.end() && it->first <= s.p.x() + max_reach; ++it) {
        const double reach = active[std::size_t(it->second)].reach;
        if ((s.p.head<2>() - slice.xy[std::size_t(it->second)]).squaredNorm() <= reach * reach)
          near.push_back(it->second);
      }
      std::sort(near.begin(), near.end());
    } else {
      for (std::size_t j = 0; j < active.size(); ++j) near.push_back(static_cast<int>(j));
    }
    if (evaluations) *evaluations += near.size();
    double density = 0.0;
    for (const int j : near) {
      const Motion o = motion(active[std::size_t(j)].traj, active[std::size_t(j)].offset + s.t);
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
