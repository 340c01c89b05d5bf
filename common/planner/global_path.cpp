#include "planner/global_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "map/path_search.hpp"

namespace dg::planner {

namespace {

// The field's zero level runs through occupied voxel centres: the surface may be this much nearer.
double blur(const map::DistanceField* field) { return field ? 0.5 * std::sqrt(3.0) * field->grid().resolution : 0.0; }

}  // namespace

GlobalPath::GlobalPath(const GlobalPathParams& params, const Eigen::Vector3d& goal) : params_(params), goal_(goal) {
  const auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!positive(params.r_a) || !positive(params.lookahead) || !(params.margin >= 0.0) || !std::isfinite(params.margin))
    throw std::invalid_argument("GlobalPathParams: r_a and lookahead must be positive, margin >= 0");
  if (!goal.allFinite()) throw std::invalid_argument("GlobalPath: goal must be finite");
}

double GlobalPath::clearance() const { return params_.r_a + params_.margin + blur(field_.get()); }

GlobalPath::Update GlobalPath::update(std::shared_ptr<const map::DistanceField> field, const Eigen::Vector3d& centre) {
  if (!centre.allFinite()) throw std::invalid_argument("GlobalPath::update: centre must be finite");
  const bool first = path_.empty(), fresh = field && field != field_;
  if (fresh) field_ = std::move(field);
  if (!first) set_progress(centre);
  const bool blocked = fresh && !first && blocked_ahead();
  Update status = Update::Kept;
  if (first || blocked) {
    std::optional<std::vector<Eigen::Vector3d>> found =
        field_ ? map::find_path(*field_, centre, goal_, clearance()) : std::vector<Eigen::Vector3d>{centre, goal_};
    if (found) {
      path_ = std::move(*found);
      status = Update::Searched;
    } else {
      status = Update::NoPath;
      if (first) path_ = {centre, goal_};
    }
    arc_.assign(1, 0.0);
    for (std::size_t k = 1; k < path_.size(); ++k) arc_.push_back(arc_.back() + (path_[k] - path_[k - 1]).norm());
    set_progress(centre);
  }
  reference_ = at(progress_ + params_.lookahead);
  return status;
}

void GlobalPath::set_progress(const Eigen::Vector3d& centre) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path_.size(); ++k) {
    const Eigen::Vector3d d = path_[k + 1] - path_[k];
    const double length = arc_[k + 1] - arc_[k];
    const double u = length > 0.0 ? std::clamp(d.dot(centre - path_[k]) / (length * length), 0.0, 1.0) : 0.0;
    const double distance = (path_[k] + u * d - centre).norm();
    if (distance < best) {  // the first of equally near points: the least progress
      best = distance;
      progress_ = arc_[k] + u * length;
    }
  }
}

Eigen::Vector3d GlobalPath::at(double s) const {
  const auto k = std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin();
  if (k == 0) return path_.front();
  if (std::size_t(k) == arc_.size()) return path_.back();
  const double length = arc_[k] - arc_[k - 1];
  return path_[k - 1] + (path_[k] - path_[k - 1]) * ((s - arc_[k - 1]) / length);
}

bool GlobalPath::clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double min) const {
  if (!field_) return true;
  const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * field_->grid().resolution)));
  for (int k = 0; k <= n; ++k)
    if (field_->distance(a + (b - a) * (n > 0 ? static_cast<double>(k) / n : 0.0)) < min) return false;
  return true;
}

bool GlobalPath::blocked_ahead() const {
  Eigen::Vector3d from = at(progress_);
  for (auto k = std::upper_bound(arc_.begin(), arc_.end(), progress_) - arc_.begin(); std::size_t(k) < path_.size();
       ++k) {
    if (!clear(from, path_[k], params_.r_a)) return true;
    from = path_[k];
  }
  return false;
}

Eigen::Vector3d GlobalPath::target(const Eigen::Vector3d& offset, const Eigen::Vector3d& from) const {
  if (path_.empty()) throw std::logic_error("GlobalPath::target before the first update");
  const Eigen::Vector3d slot = reference_ + offset;
  return clear(from, slot, clearance()) ? slot : reference_;
}

}  // namespace dg::planner
