#pragma once
// Planar polygon regions for formation shapes: an outer ring with optional holes, any orientation,
// non-convex allowed. Everything PAAS needs from 2-D geometry and nothing more: validation with
// messages a person can act on, even-odd containment, boundary distance, lattice sampling and the
// minimum enclosing circle that defines the DVS circumscribed radius.
#include <Eigen/Core>

#include <stdexcept>
#include <vector>

namespace dg::formation {

// Every bad input of this library (geometry, counts, events, positions) raises this.
struct FormationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Ring = std::vector<Eigen::Vector2d>;  // closed implicitly: the last vertex joins the first

struct Region {
  Ring outer;
  std::vector<Ring> holes;
};

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};

double signed_area(const Ring& ring);  // > 0 for counter-clockwise rings
double area(const Region& region);     // outer minus holes, orientation-free

// Even-odd rule over all rings, so a point in a hole is outside. Points exactly on an edge may go
// either way; lattice_points() keeps a margin so PAAS never produces such points.
bool contains(const Region& region, const Eigen::Vector2d& p);
double boundary_distance(const Region& region, const Eigen::Vector2d& p);

// Throws FormationError naming the problem: fewer than 3 vertices, more than limits::kMaxVertices
// or limits::kMaxHoles, a non-finite coordinate or one beyond limits::kMaxShapeCoordinate, a
// repeated vertex, zero area, self-intersection (including touching; found in O(E log E) for E
// edges), a hole that crosses or lies outside the outer ring or inside another hole, or a sliver
// (area below limits::kMinAreaRatio of the bounding box's diagonal squared).
void validate(const Region& region);

// Points c + ((i + offset)·h, (j + offset)·h) of the axis-aligned lattice centred on the region's
// bounding-box centre c (so symmetric shapes get symmetric point sets) that lie inside the region
// at least `margin` from its boundary, ordered row by row (y, then x). offset = 0 puts a point on c.
std::vector<Eigen::Vector2d> lattice_points(const Region& region, double h, double offset, double margin);

// Smallest circle containing all points (Welzl, deterministic order). Throws if `points` is empty.
Circle min_enclosing_circle(const std::vector<Eigen::Vector2d>& points);

}  // namespace dg::formation
