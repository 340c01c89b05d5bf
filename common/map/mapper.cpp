#include "map/mapper.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dg::map {
namespace {

octomap::point3d point(const Eigen::Vector3d& p) { return {float(p.x()), float(p.y()), float(p.z())}; }

}  // namespace

Mapper::Mapper(const MapperParams& p) : params_(p) {
  const Eigen::AlignedBox3d& b = p.bounds;
  if (!b.min().allFinite() || !b.max().allFinite() || (b.max() - b.min()).minCoeff() <= 0.0)
    throw std::invalid_argument("mapper: bounds must be finite with min < max on every axis");
  if (!std::isfinite(p.resolution) || !(p.resolution > 0.0) || !std::isfinite(p.max_range) || !(p.max_range > 0.0))
    throw std::invalid_argument("mapper: resolution and max_range must be finite and > 0");
  // OctoMap addresses 2^16 cells per axis around the origin.
  if (b.min().cwiseAbs().maxCoeff() >= 32000.0 * p.resolution ||
      b.max().cwiseAbs().maxCoeff() >= 32000.0 * p.resolution)
    throw std::invalid_argument("mapper: bounds exceed the octree's extent at this resolution");
  tree_ = std::make_unique<octomap::OcTree>(p.resolution);
  octomap::point3d lo = point(b.min()), hi = point(b.max());
  tree_->setBBXMin(lo);
  tree_->setBBXMax(hi);
  tree_->useBBXLimit(true);
}

Mapper::~Mapper() = default;
Mapper::Mapper(Mapper&&) noexcept = default;
Mapper& Mapper::operator=(Mapper&&) noexcept = default;

CloudStatus Mapper::insert(const Eigen::Vector3d& origin, const Points& points) {
  const CloudStatus status = stats_.admit(origin, points, params_.max_points, "mapper");
  if (status != CloudStatus::accepted) return status;
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& q : points) cloud.push_back(q.x(), q.y(), q.z());
  tree_->insertPointCloud(cloud, point(origin), params_.max_range);
  return status;
}

std::vector<std::uint8_t> Mapper::serialize() const {
  // The stream of OcTree::writeBinaryConst, byte for byte: its header, then its const node writer.
  // Not the call itself, because Debian's liboctomap is built without NDEBUG and that call prints
  // " done." to stderr every time, twice a second in dg-mapper.
  std::ostringstream out(std::ios::binary);
  out << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first "
         "line as it is!)\n#\n"
      << "id " << tree_->getTreeType() << "\nsize " << tree_->size() << "\nres " << tree_->getResolution()
      << "\ndata\n";
  tree_->writeBinaryData(out);
  const std::string bytes = out.str();
  return {bytes.begin(), bytes.end()};
}

Occupancy Mapper::occupancy(const Eigen::Vector3d& p) const {
  if (!params_.bounds.contains(p)) return Occupancy::unknown;
  const octomap::OcTreeNode* node = tree_->search(point(p));
  if (!node) return Occupancy::unknown;
  return tree_->isNodeOccupied(node) ? Occupancy::occupied : Occupancy::free;
}

}  // namespace dg::map
