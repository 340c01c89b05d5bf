#pragma once
// The global reference of the SF baseline (Quan et al., ICRA 2022, "Distributed swarm trajectory
// optimization for formation flight in dense environments"): a path of the formation's centre to the
// goal from an A* search on the swarm map (map/path_search.hpp), and every drone's target along it
// for Agent::plan_to_goal. Aimed at its slot at the goal instead, a drone of a formation wider than a
// gap flies straight at the wall and stalls in front of it. SF has no virtual structure: the path only says where to
// go; the graph-Laplacian cost (planner/laplacian.hpp), which ignores scale, and the swarm clearance keep the shape, so
// the formation may shrink through a gap but is never told to.
//
// The path and the targets keep `clearance` = r_a + margin + half a voxel diagonal from the map's
// occupied voxels (the field runs through their centres, the surface may be that much nearer).
// The formation's progress is the arc length of the point of the path nearest its centre; the
// reference point lies `lookahead` further on (the goal near the end). A drone's target is the
// reference point plus its slot offset while the straight way from the drone to that point keeps
// the clearance, else the reference point itself: in front of a gap the outer drones aim into it
// and the formation closes up, past it they spread out again. [decision] The slot or the reference
// point, nothing between: a target pulled in only as far as needed (the point nearest the slot with
// a clear way) passed every gap down to 1.2 m, faster than dg, as it is a deformation per drone,
// which SF does not have. The plain rule's price: the outer two of a diamond share the reference
// point in front of a gap, so their plans, which end at their targets, come too close at the end
// and are refused (they fly on their previous ones), and a drone left behind at the edge of an
// opening can stall there (docs/benchmarks.md).
#include <Eigen/Core>

#include <memory>
#include <vector>

#include "map/distance_field.hpp"

namespace dg::planner {

struct GlobalPathParams {
  double r_a{};   // agent radius, m: the mission's, set by the caller (0 until then, which is rejected)
  double margin;  // m beyond r_a
  // m: how far ahead along the path the formation's target is taken.
  double lookahead;
};

class GlobalPath {
 public:
  // Throws std::invalid_argument unless r_a and lookahead are positive, margin >= 0 and goal finite.
  GlobalPath(const GlobalPathParams& params, const Eigen::Vector3d& goal);

  enum class Update {
    Kept,      // the path still holds
    Searched,  // a new path from the centre
    NoPath,    // the search found none: the last path stays (the straight line if there was none)
  };
  // Once per guidance cycle with the latest swarm map's field (null before the first) and the
  // formation's centre. The first call, and every call with a new field (another object than the
  // last one's) on which the path ahead of the progress comes within r_a of an occupied voxel
  // centre (blocked: the margins are what lets a path just found pass between its lattice points),
  // search from the centre; with no field yet the path is the straight line. The field is kept for the targets. Throws
  // std::invalid_argument on a non-finite centre, and as map::find_path when the centre lies outside the field.
  Update update(std::shared_ptr<const map::DistanceField> field, const Eigen::Vector3d& centre);

  Eigen::Vector3d reference() const { return reference_; }
  // The target of the drone at `from` whose slot lies at `offset` from the centre (see above).
  // Throws std::logic_error before the first update.
  Eigen::Vector3d target(const Eigen::Vector3d& offset, const Eigen::Vector3d& from) const;

  const std::vector<Eigen::Vector3d>& path() const { return path_; }
  double clearance() const;  // the search's and the targets', m

 private:
  Eigen::Vector3d at(double s) const;  // the point s m along the path, clamped to its ends
  // Whether the segment a-b keeps `min` from the field's zero level (sampled every half voxel; no
  // field: yes).
  bool clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double min) const;
  bool blocked_ahead() const;  // the path from the progress on comes within r_a (see update)
  void set_progress(const Eigen::Vector3d& centre);

  GlobalPathParams params_;
  Eigen::Vector3d goal_;
  std::shared_ptr<const map::DistanceField> field_;
  std::vector<Eigen::Vector3d> path_;
  std::vector<double> arc_;  // arc length at each vertex of path_
  double progress_ = 0.0;
  Eigen::Vector3d reference_ = Eigen::Vector3d::Zero();
};

}  // namespace dg::planner
