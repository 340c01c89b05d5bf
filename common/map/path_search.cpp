#include "map/path_search.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace dg::map {

namespace {

struct Open {
  double f, g;
  long cell;
  // std::priority_queue pops the largest: the smallest f first, on a tie the deepest g (it is the
  // nearer to the goal, so the search runs straight on in open space instead of widening).
  bool operator<(const Open& o) const { return f != o.f ? f > o.f : g < o.g; }
};

}  // namespace

std::optional<std::vector<Eigen::Vector3d>> find_path(const DistanceField& field, const Eigen::Vector3d& start,
                                                      const Eigen::Vector3d& goal, double clearance) {
  const GridGeometry& grid = field.grid();
  const auto cell_of = [&grid](const Eigen::Vector3d& p, const char* what) {
    const Eigen::Vector3i c = grid.cell(p);
    if (!p.allFinite() || !grid.contains(c))
      throw std::invalid_argument(std::string("find_path: ") + what + " is not finite or outside the map");
    return c;
  };
  const Eigen::Vector3i from = cell_of(start, "start"), to = cell_of(goal, "goal");
  if (!std::isfinite(clearance)) throw std::invalid_argument("find_path: clearance must be finite");
  if (from == to) return std::vector<Eigen::Vector3d>{start, goal};
  if (field.at(to) < clearance) return std::nullopt;

  const long n = grid.cells();
  const auto cell_at = [&grid](long i) {
    const int x = int(i % grid.size.x()), y = int(i / grid.size.x() % grid.size.y());
    return Eigen::Vector3i(x, y, int(i / (long(grid.size.x()) * grid.size.y())));
  };
  const auto h = [&](const Eigen::Vector3i& c) { return (grid.center(c) - grid.center(to)).norm(); };
  std::vector<double> g(std::size_t(n), std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(std::size_t(n), -1);  // <= 2^24 cells (OccupancyMap's bound)
  std::vector<char> closed(std::size_t(n), 0);
  std::priority_queue<Open> open;
  const long source = grid.index(from), target = grid.index(to);
  g[std::size_t(source)] = 0.0;
  open.push({h(from), 0.0, source});
  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    if (closed[std::size_t(top.cell)]) continue;
    closed[std::size_t(top.cell)] = 1;
    if (top.cell == target) break;
    const Eigen::Vector3i c = cell_at(top.cell);
    const double here = field.at(c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i m = c + Eigen::Vector3i(dx, dy, dz);
          if ((dx == 0 && dy == 0 && dz == 0) || !grid.contains(m)) continue;
          const double value = field.at(m);
          if (value < clearance && !(value > here)) continue;  // into inflated space only to climb out
          const long k = grid.index(m);
          const double step = grid.resolution * std::sqrt(double(dx * dx + dy * dy + dz * dz));
          if (closed[std::size_t(k)] || top.g + step >= g[std::size_t(k)]) continue;
          g[std::size_t(k)] = top.g + step;
          parent[std::size_t(k)] = std::int32_t(top.cell);
          open.push({g[std::size_t(k)] + h(m), g[std::size_t(k)], k});
        }
  }
  if (!closed[std::size_t(target)]) return std::nullopt;

  std::vector<Eigen::Vector3i> cells;  // goal to start
  for (long i = target; i != -1; i = parent[std::size_t(i)]) cells.push_back(cell_at(i));
  std::vector<Eigen::Vector3d> path{start};
  for (std::size_t k = cells.size() - 2; k >= 1; --k)  // the turns; the end cells are start and goal
    if (cells[k - 1] - cells[k] != cells[k] - cells[k + 1]) path.push_back(grid.center(cells[k]));
  path.push_back(goal);
  return path;
}

}  // namespace dg::map
