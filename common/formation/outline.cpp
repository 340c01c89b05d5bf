#include "formation/outline.hpp"

#include <algorithm>

namespace dg::formation {

std::set<int> outline_agents(const Formation& formation) {
  std::vector<std::pair<Eigen::Vector2d, int>> pts;
  for (const auto& s : formation.slots)
    if (s.agent >= 0) pts.emplace_back(s.offset.head<2>(), s.agent);
  std::set<int> out;
  if (pts.size() <= 3) {
    for (const auto& p : pts) out.insert(p.second);
    return out;
  }
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.first.x() < b.first.x() || (a.first.x() == b.first.x() && a.first.y() < b.first.y());
  });
  // Andrew's monotone chain for the strict hull, then every slot on a hull edge too: a square's
  // side agents see as much as its corners.
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  constexpr double eps = 1e-9;
  std::vector<Eigen::Vector2d> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t base = hull.size();
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector2d& p = pts[pass == 0 ? k : pts.size() - 1 - k].first;
      while (hull.size() >= base + 2 && cross(hull[hull.size() - 2], hull.back(), p) <= eps) hull.pop_back();
      hull.push_back(p);
    }
    hull.pop_back();  // the last point of a pass starts the next
  }
  const auto on_edge = [&](const Eigen::Vector2d& p) {
    for (std::size_t e = 0; e < hull.size(); ++e) {
      const Eigen::Vector2d& a = hull[e];
      const Eigen::Vector2d& b = hull[(e + 1) % hull.size()];
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      if ((a + t * (b - a) - p).norm() < 1e-6) return true;
    }
    return false;
  };
  for (const auto& [p, agent] : pts)
    if (on_edge(p)) out.insert(agent);
  return out;
}

}  // namespace dg::formation
