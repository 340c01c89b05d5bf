#include "guidance/dvs.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace dg::guidance {

Gain gain_x(double r, double alpha) { return {alpha * r, alpha, r, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0}; }

Gain gain_y(double r, double alpha) {
  const double ia = 1.0 / alpha, ia2 = ia * ia, ia3 = ia2 * ia;
  return {r * ia, ia, -r * ia2, 0.0, -ia2, 2.0 * r * ia3, 0.0, 2.0 * ia3, -6.0 * r * ia3 * ia};
}

GainRates gain_rates(const Gain& g, double rd, double ad, double rdd, double add) {
  GainRates out;
  out.d1 = g.dr * rd + g.da * ad;
  out.d2 = g.dr * rdd + g.da * add + g.drr * rd * rd + 2.0 * g.dra * rd * ad + g.daa * ad * ad;
  out.j1 << g.drr * rd + g.dra * ad, g.dra * rd + g.daa * ad, g.dr, g.da, 0.0, 0.0;
  out.j2 << g.drr * rdd + g.dra * add + 2.0 * g.drra * rd * ad + g.draa * ad * ad,
      g.dra * rdd + g.daa * add + g.drra * rd * rd + 2.0 * g.draa * rd * ad + g.daaa * ad * ad,
      2.0 * (g.drr * rd + g.dra * ad), 2.0 * (g.dra * rd + g.daa * ad), g.dr, g.da;
  return out;
}

DvsHead state_at(const traj::Trajectory& dvs, std::int64_t t_ns) {
  if (dvs.dim() != Dvs::kDim) throw std::invalid_argument("state_at: a DVS trajectory has 5 dimensions");
  const double t = dvs.local_time(t_ns);
  DvsHead s;
  for (int k = 0; k < 3; ++k) s.col(k) = dvs.derivative(t, k);
  return s;
}

Eigen::Matrix<double, 3, Dvs::kDim> slot_jacobian(const Dvs& dvs, const Eigen::Vector3d& p_ic, double r0) {
  const Gain gx = gain_x(dvs.r, dvs.alpha), gy = gain_y(dvs.r, dvs.alpha);
  Eigen::Matrix<double, 3, Dvs::kDim> J = Eigen::Matrix<double, 3, Dvs::kDim>::Zero();
  J.leftCols<3>().setIdentity();
  J(0, kR) = gx.dr * p_ic.x() / r0;
  J(0, kAlpha) = gx.da * p_ic.x() / r0;
  J(1, kR) = gy.dr * p_ic.y() / r0;
  J(1, kAlpha) = gy.da * p_ic.y() / r0;
  return J;
}

Eigen::Matrix3Xd slot_positions(const formation::Formation& formation, const Dvs& dvs) {
  Eigen::Matrix3Xd p(3, formation.slots.size());
  for (std::size_t i = 0; i < formation.slots.size(); ++i) p.col(i) = dvs.slot(formation.slots[i].offset, formation.r0);
  return p;
}

Eigen::Matrix3Xd slot_positions(const formation::Formation& formation, const traj::Trajectory& dvs, std::int64_t t_ns) {
  return slot_positions(formation, formation::dvs_at(dvs, t_ns));
}

std::optional<Vector5d> fit_sigma(const formation::Formation& formation,
                                  const std::map<int, Eigen::Vector3d>& positions) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;  // (position, offset p_ic)
  for (const auto& slot : formation.slots)
    if (auto it = positions.find(slot.agent); it != positions.end()) pairs.emplace_back(it->second, slot.offset);
  if (pairs.empty()) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), d = Eigen::Vector3d::Zero();  // centroids
  for (const auto& [p, o] : pairs) {
    c += p;
    d += o;
  }
  c /= double(pairs.size());
  d /= double(pairs.size());
  // p - c = s (o - d) in xy: s = sum (p - c).(o - d) / sum |o - d|^2.
  double num = 0.0, den = 0.0;
  for (const auto& [p, o] : pairs) {
    num += (p - c).head<2>().dot((o - d).head<2>());
    den += (o - d).head<2>().squaredNorm();
  }
  const double s = (den > 1e-12 && num > 0.0) ? num / den : formation.r / formation.r0;
  Dvs fit{Eigen::Vector3d::Zero(), s * formation.r0, 1.0};
  fit.p_W = c - fit.gain(formation.r0).cwiseProduct(d);  // the mean offset lands on the mean position
  return fit.to_vector();
}

std::vector<Eigen::Vector2d> hull_corners(const formation::Formation& formation) {
  std::vector<Eigen::Vector2d> points;
  for (const formation::Slot& slot : formation.slots) points.push_back(slot.offset.head<2>() / formation.r0);
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  // Andrew's monotone chain: lower hull left to right, then upper hull back.
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point is the first
  return hull;
}

std::vector<std::pair<int, int>> neighbour_pairs(const formation::Formation& formation) {
  // Stretching by at most kMaxStretch shrinks any offset difference by at most that factor.
  const double reach = kMaxStretch * formation.l_min;
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(formation.slots.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector3d d = formation.slots[i].offset - formation.slots[j].offset;
      if (d.head<2>().norm() <= reach) pairs.emplace_back(i, j);
    }
  return pairs;
}

double slot_spacing(const formation::Formation& formation, const std::vector<std::pair<int, int>>& pairs, double r,
                    double alpha) {
  const Eigen::Vector3d gain = Dvs{Eigen::Vector3d::Zero(), r, alpha}.gain(formation.r0);
  double d = std::numeric_limits<double>::infinity();
  for (const auto& [i, j] : pairs)
    d = std::min(d, (formation.slots[i].offset - formation.slots[j].offset).cwiseProduct(gain).norm());
  return d;
}

std::optional<DvsHead> plan_start(const traj::Trajectory* last, const formation::Formation& formation,
                                  const std::map<int, Eigen::Vector3d>& positions, std::int64_t t_ns,
                                  const std::map<int, Eigen::Vector3d>& velocities) {
  if (last) return state_at(*last, t_ns);
  const auto sigma = fit_sigma(formation, positions);
  if (!sigma) return std::nullopt;
  DvsHead head = DvsHead::Zero();
  head.col(0) = *sigma;
  int moving = 0;
  for (const auto& slot : formation.slots)
    if (const auto it = velocities.find(slot.agent); it != velocities.end()) {
      head.col(1).head<3>() += it->second;
      ++moving;
    }
  if (moving > 0) head.col(1).head<3>() /= moving;
  return head;
}

}  // namespace dg::guidance
