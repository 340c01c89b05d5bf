#pragma once
// DVS primitive path search [paper III-B, design.md §4.3]. Straight primitives from the centroid along
// directions around the goal direction (yaw and pitch offsets), each with (r, alpha) variants held
// constant along it. Score S = 1 / (w_d c_d + w_o c_o + w_e c_e) with
//   c_d = (mean over the slots of |deformed - undeformed slot offset| / r_a)^2   (r_a: the
//         assignment's scale). [decision] The paper scores ((r - r_a) / r_a)^2 and (alpha - 1)^2;
//         bounded by 1 as r -> 0, its scale term made shrinking to a quarter cheaper than a
//         moderate stretch, so the drones moved farther than the gap needed (docs/decisions.md D21)
//   c_o = occupied fraction of the deformed body ellipsoid sampled along the primitive
//   c_e = 1 - cos(goal direction, primitive direction)   ([decision]: the paper's cosine rewards pointing away)
// A variant is rejected when its deformed slots break l_s, or when a slot comes closer than the
// clearance (+ clearance_slack, see search.cpp) to an obstacle anywhere along the primitive.
// Only when no variant keeps every slot clear (obstacles inside the formation, e.g. a forest whose
// trees stand closer than the formation is wide) a second tier accepts variants whose blocked slots
// an agent can step around: [decision] as in the paper, where c_o merely scores obstacles inside
// the body, but bounded — at any time at most max_sidestep_fraction of the slots are blocked and
// each has a free point at most `sidestep` m to its side (across the direction of travel) that
// keeps sidestep_spacing l_s from every other slot. A wall or a gap too narrow for the formation
// offers no such point, so that case still holds the swarm rather than squeezing it.
// Hysteresis: the previous choice is kept while it stays valid and costs at most
// best (1 + hysteresis) + hysteresis_floor (the floor matters where the best costs about 0), unless
// the best ends at the goal and the previous does not.
#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

#include "formation/paas.hpp"
#include "guidance/environment.hpp"

namespace dg::guidance {

struct SearchParams {
  std::vector<double> yaw_deg, pitch_deg;  // the primitives' directions relative to the goal's, deg
  std::vector<double> scales;              // r / r_a; the tightest spacing-safe r is added per alpha
  // alpha > 1 narrows the formation across y (x gain alpha s, y gain s / alpha), alpha < 1 along x.
  std::vector<double> alphas;
  double horizon;  // m, plus horizon_per_r * r: a large DVS needs longer to reshape
  double horizon_per_r;
  double step;  // least advance of the slot check along a primitive, m: a dip below the
                // clearance shallower than step / 2 can slip between two checks
  double w_d, w_o, w_e;
  double hysteresis, hysteresis_floor;  // keep the last if cost <= best (1 + h) + floor
  double clearance_slack;               // m the search adds to the slot clearance where it can
  double spacing_slack;                 // the tightest scale variant keeps (1 + this) l_s, capped at r_a
  double sidestep;                      // m, second tier (see above)
  double max_sidestep_fraction;
  double sidestep_spacing;
  double sidestep_sample;  // m between the second tier's checks along a primitive
};

// Which degrees of freedom of the DVS may deform (GuidanceParams::deform). Switching them off gives
// the comparison methods of the gap benchmark on the same pipeline: without `affine` the DVS only
// scales (alpha = 1), without both it is a rigid virtual structure (r = the assignment's, alpha = 1).
// The search then offers only the allowed variants and the optimizer keeps the fixed ones fixed.
struct Deformation {
  bool scale = true;   // r may differ from the assignment's (the scales list and the tightest variant)
  bool affine = true;  // alpha may differ from 1 (the alphas list)
};

struct Primitive {
  int yaw = 0, pitch = 0, variant = 0;  // indices into the library (the identity used by hysteresis)
  Eigen::Vector3d direction, end;
  double r = 0.0, alpha = 1.0;
  double cost = 0.0;      // 1 / S
  bool to_goal = false;   // ends at the goal
  bool sidestep = false;  // second tier: some slots meet obstacles the agents step around
};

struct SearchStats {
  int candidates = 0, rejected_spacing = 0, rejected_collision = 0, rejected_sidestep = 0;
};

class PrimitiveSearch {
 public:
  explicit PrimitiveSearch(SearchParams params, Deformation deform = {})
      : params_(std::move(params)), deform_(deform) {}

  // Best valid primitive from p_W towards the goal for the formation at its scale r_a = formation.r,
  // keeping slots l_s apart and `clearance` from obstacles; env null = free space. Empty when no
  // variant passes.
  std::optional<Primitive> search(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal,
                                  const formation::Formation& formation, double l_s, double clearance,
                                  const Environment* env);
  void reset() { last_.reset(); }  // forget the hysteresis (e.g. new assignment)
  const SearchStats& stats() const { return stats_; }
  const SearchParams& params() const { return params_; }

 private:
  SearchParams params_;
  Deformation deform_;
  std::optional<Primitive> last_;
  SearchStats stats_;
};

// The smallest r (<= r_hi) at which the slots at stretch alpha keep every listed pair >= l_s apart;
// r_hi if even r_hi does not.
double tightest_scale(const formation::Formation& formation, const std::vector<std::pair<int, int>>& pairs,
                      double alpha, double l_s, double r_hi);

}  // namespace dg::guidance
