#include "formation/lloyd.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <string>

namespace dg::formation {
namespace {

using Eigen::Vector2d;

// Uniform bucket grid over the generators, about one per bucket. Every bucket also keeps a copy of
// the generators of its 3×3 neighbourhood, so a query is one contiguous scan; that is exact when the
// nearest one found is within one cell (almost always), otherwise the search widens ring by ring.
class BucketGrid {
 public:
  BucketGrid(const Eigen::AlignedBox2d& box, double cell)
      : origin_(box.min()),
        cell_(cell),
        nx_(std::max(1, static_cast<int>(std::ceil(box.sizes().x() / cell)))),
        ny_(std::max(1, static_cast<int>(std::ceil(box.sizes().y() / cell)))) {}

  int bucket(const Vector2d& p) const {
    return coord(p.y() - origin_.y(), ny_) * nx_ + coord(p.x() - origin_.x(), nx_);
  }

  void rebuild(const std::vector<Vector2d>& points) {  // counting sorts keep index order
    const int buckets = nx_ * ny_;
    start_.assign(buckets + 1, 0);
    bucket_of_.resize(points.size());
    for (std::size_t g = 0; g < points.size(); ++g) ++start_[(bucket_of_[g] = bucket(points[g])) + 1];
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    items_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t g = 0; g < points.size(); ++g) items_[fill[bucket_of_[g]]++] = static_cast<int>(g);

    near_start_.assign(buckets + 1, 0);
    near_.clear();
    for (int y = 0; y < ny_; ++y)
      for (int x = 0; x < nx_; ++x) {
        for (int yy = std::max(0, y - 1); yy <= std::min(ny_ - 1, y + 1); ++yy)
          for (int xx = std::max(0, x - 1); xx <= std::min(nx_ - 1, x + 1); ++xx)
            for (int k = start_[yy * nx_ + xx]; k < start_[yy * nx_ + xx + 1]; ++k)
              near_.push_back({points[items_[k]], items_[k]});
        near_start_[y * nx_ + x + 1] = static_cast<int>(near_.size());
      }
  }

  struct Nearest {
    int g;          // nearest point (ties to the lower index)
    double d2;      // its squared distance
    double others;  // a lower bound of the distance to every other point
  };

  // Nearest point to q, which lies in bucket b.
  Nearest nearest(const std::vector<Vector2d>& points, const Vector2d& q, int b) const {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity(), second_d = best_d;
    auto consider = [&](const Vector2d& p, int g) {
      const double d = (p - q).squaredNorm();
      if (d < best_d || (d == best_d && g < best))
        second_d = best_d, best = g, best_d = d;
      else if (d < second_d)
        second_d = d;
    };
    for (int k = near_start_[b]; k < near_start_[b + 1]; ++k) consider(near_[k].p, near_[k].g);
    auto scan = [&](int x, int y) {
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return;
      for (int k = start_[y * nx_ + x]; k < start_[y * nx_ + x + 1]; ++k) consider(points[items_[k]], items_[k]);
    };
    const int cx = b % nx_, cy = b / nx_;
    double seen = cell_;  // every point closer than this has been considered
    for (int k = 2; !(best_d <= seen * seen); ++k) {
      if (k > std::max(nx_, ny_)) {
        seen = std::numeric_limits<double>::infinity();
        break;
      }
      for (int dx = -k; dx <= k; ++dx) scan(cx + dx, cy - k), scan(cx + dx, cy + k);
      for (int dy = -k + 1; dy < k; ++dy) scan(cx - k, cy + dy), scan(cx + k, cy + dy);
      seen = k * cell_;
    }
    return {best, best_d, std::min(std::sqrt(second_d), seen)};
  }

 private:
  struct Near {
    Vector2d p;
    int g;
  };
  int coord(double d, int n) const { return std::clamp(static_cast<int>(d / cell_), 0, n - 1); }
  Vector2d origin_;
  double cell_;
  int nx_, ny_;
  std::vector<int> start_, items_, bucket_of_, near_start_;
  std::vector<Near> near_;
};

bool convex(const Region& region) {  // for a simple polygon: every turn the same way
  if (!region.holes.empty()) return false;
  const Ring& r = region.outer;
  bool left = false, right = false;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vector2d a = r[(i + 1) % r.size()] - r[i], b = r[(i + 2) % r.size()] - r[(i + 1) % r.size()];
    const double turn = a.x() * b.y() - a.y() * b.x();
    left |= turn > 0, right |= turn < 0;
  }
  return !(left && right);
}

double min_distance(const std::vector<Vector2d>& points) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < points.size(); ++a)
    for (std::size_t b = a + 1; b < points.size(); ++b) d = std::min(d, (points[a] - points[b]).squaredNorm());
  return std::sqrt(d);
}

// n points of the rectangular grid (with the given lattice offset) clipped to the region: the
// coarsest such grid with at least n points inside, minus the surplus points nearest the boundary.
// Empty if the region is too thin for n points.
std::vector<Vector2d> grid_seeds(const Region& region, int n, double offset, double margin) {
  double spacing = 1.2 * std::sqrt(area(region) / n);
  std::vector<Vector2d> grid;
  for (int attempt = 0; attempt < 1000; ++attempt, spacing *= 0.98)
    if ((grid = lattice_points(region, spacing, offset, margin)).size() >= static_cast<std::size_t>(n)) break;
  if (grid.size() < static_cast<std::size_t>(n)) return {};
  std::vector<double> clearance(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) clearance[i] = boundary_distance(region, grid[i]);
  std::vector<std::size_t> order(grid.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return clearance[a] > clearance[b]; });
  order.resize(n);
  std::sort(order.begin(), order.end());
  std::vector<Vector2d> seeds;
  for (std::size_t i : order) seeds.push_back(grid[i]);
  return seeds;
}

// The weighted samples of a region and the Voronoi partition of them by a set of generators.
class Sampling {
 public:
  Sampling(const Region& region, int n, const LloydParams& params) : n_(n) {
    Eigen::AlignedBox2d box;
    for (const Vector2d& p : region.outer) box.extend(p);
    margin_ = 1e-9 * box.sizes().norm();
    const double region_area = area(region);
    // Refine the lattice until every cell can hold several samples.
    double h = std::sqrt(region_area / std::max(params.min_samples, params.samples_per_agent * n));
    for (int refine = 0; refine < 8; ++refine, h *= 0.5)
      if ((samples_ = lattice_points(region, h, 0.5, margin_)).size() >= 4 * static_cast<std::size_t>(n)) break;
    if (samples_.size() < 4 * static_cast<std::size_t>(n))
      throw FormationError("region too thin to sample " + std::to_string(n) + " agents");
    weight_.assign(samples_.size(), h * h);
    if (params.density) {
      double total = 0;
      for (std::size_t i = 0; i < samples_.size(); ++i) {
        const double rho = params.density(samples_[i]);
        if (!(rho >= 0) || !std::isfinite(rho))
          throw FormationError("density must be finite and >= 0, got " + std::to_string(rho));
        total += weight_[i] *= rho;
      }
      if (!(total > 0)) throw FormationError("density is zero over the whole region");
    }
    buckets_.emplace(box, std::sqrt(region_area / n));
    for (const Vector2d& q : samples_) sample_bucket_.push_back(buckets_->bucket(q));
    bound_.resize(samples_.size());
  }

  double margin() const { return margin_; }
  const std::vector<Vector2d>& samples() const { return samples_; }
  int owner(std::size_t sample) const { return owner_[sample]; }
  double mass(int k) const { return mass_[k]; }
  Vector2d centroid(int k) const { return moment_[k] / mass_[k]; }

  // Forget the last partition: the next one starts from new seeds.
  void restart() {
    owner_.assign(samples_.size(), -1);
    previous_.clear();
  }

  // Assigns every sample to its nearest generator; returns the energy and how many samples moved.
  // Between Lloyd steps a sample keeps its generator without a search while it is provably still
  // the nearest: its distance is below a lower bound of the distance to every other generator,
  // which shrinks by the largest generator move (Hamerly's bound for k-means).
  std::pair<double, std::size_t> partition(const std::vector<Vector2d>& g) {
    double drift = previous_.empty() ? std::numeric_limits<double>::infinity() : 0.0;
    for (std::size_t k = 0; k < previous_.size(); ++k) drift = std::max(drift, (g[k] - previous_[k]).norm());
    previous_ = g;
    bool built = false;
    mass_.assign(n_, 0.0);
    moment_.assign(n_, Vector2d::Zero());
    double energy = 0;
    std::size_t changed = 0;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      int k = owner_[i];
      double d2 = k >= 0 ? (samples_[i] - g[k]).squaredNorm() : 0.0;
      bound_[i] -= drift;
      if (k < 0 || !(bound_[i] > 0 && d2 < bound_[i] * bound_[i])) {
        if (!built) buckets_->rebuild(g), built = true;
        const BucketGrid::Nearest nearest = buckets_->nearest(g, samples_[i], sample_bucket_[i]);
        changed += k != nearest.g;
        owner_[i] = k = nearest.g;
        d2 = nearest.d2;
        bound_[i] = nearest.others;
      }
      energy += weight_[i] * d2;
      mass_[k] += weight_[i];
      moment_[k] += weight_[i] * samples_[i];
    }
    return {energy, changed};
  }

 private:
  int n_;
  double margin_;
  std::vector<Vector2d> samples_;
  std::vector<double> weight_;
  std::optional<BucketGrid> buckets_;
  std::vector<int> sample_bucket_, owner_;
  std::vector<double> bound_;       // per sample: lower bound of the distance to other generators
  std::vector<Vector2d> previous_;  // generators of the last partition
  std::vector<double> mass_;
  std::vector<Vector2d> moment_;
};

// Lloyd iterations from `seeds` until the stopping rule of the header.
Cvt iterate(const Region& region, Sampling& sampling, std::vector<Vector2d> seeds, const LloydParams& params) {
  const int n = static_cast<int>(seeds.size());
  const double margin = sampling.margin();
  // In a convex region a mean of samples is as far inside as the samples are. Otherwise a
  // generator's distance to the boundary, once measured, bounds it from below after small moves.
  const bool may_leave = !convex(region);
  std::vector<double> clearance(n, 0.0);
  Cvt cvt{std::move(seeds), 0.0, 0, 0.0};
  sampling.restart();
  std::vector<Vector2d>& g = cvt.points;
  std::vector<char> outside(n);
  double previous = std::numeric_limits<double>::infinity();
  for (;; ++cvt.iterations) {
    const auto [energy, changed] = sampling.partition(g);
    cvt.energy = energy;
    if ((cvt.iterations > 0 && changed == 0) || previous - energy <= params.tolerance * energy ||
        cvt.iterations >= params.max_iterations)
      return cvt;
    previous = energy;

    bool any_outside = false;
    std::fill(outside.begin(), outside.end(), 0);
    for (int k = 0; k < n; ++k) {
      if (sampling.mass(k) == 0) continue;  // a cell with no samples keeps its generator
      const Vector2d c = sampling.centroid(k);
      clearance[k] -= (c - g[k]).norm();
      g[k] = c;
      if (!may_leave || clearance[k] >= margin) continue;
      clearance[k] = contains(region, c) ? boundary_distance(region, c) : 0.0;
      any_outside |= outside[k] = clearance[k] < margin;
    }
    if (!any_outside) continue;
    std::vector<double> best(n, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < sampling.samples().size(); ++i) {
      const int k = sampling.owner(i);
      const double d = (sampling.samples()[i] - sampling.centroid(k)).squaredNorm();
      if (outside[k] && d < best[k]) best[k] = d, g[k] = sampling.samples()[i], clearance[k] = margin;
    }
  }
}

}  // namespace

Cvt lloyd(const Region& region, int n, const LloydParams& params) {
  if (n < 1) throw FormationError("Lloyd needs at least one agent, got " + std::to_string(n));
  if (params.samples_per_agent < 1 || params.min_samples < 1 || !(params.tolerance >= 0) || params.max_iterations < 0)
    throw FormationError("Lloyd parameters: samples must be >= 1, tolerance and iterations >= 0");
  Sampling sampling(region, n, params);
  std::optional<Cvt> best;
  double best_spacing = 0;
  const std::vector<double> offsets =
      params.grid_offset ? std::vector<double>{*params.grid_offset} : std::vector<double>{0.0, 0.5};
  for (double offset : offsets) {
    std::vector<Vector2d> seeds = grid_seeds(region, n, offset, sampling.margin());
    if (seeds.empty()) continue;
    Cvt cvt = iterate(region, sampling, std::move(seeds), params);
    cvt.grid_offset = offset;
    // Uniform density: the larger minimum distance (r ∝ 1/l_min); else the CVT objective itself.
    const double spacing = params.density ? 0.0 : min_distance(cvt.points);
    if (!best || spacing > best_spacing || (spacing == best_spacing && cvt.energy < best->energy))
      best = std::move(cvt), best_spacing = spacing;
  }
  if (!best) throw FormationError("region too thin to seed " + std::to_string(n) + " agents");
  return *best;
}

}  // namespace dg::formation
