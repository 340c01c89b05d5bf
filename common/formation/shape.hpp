#pragma once
// Formation shapes: horizontal layers of polygon regions (design.md §4.1, §6.1).
//
// Units. x and y are in the shape's own units (any: a file may be drawn in pixels); PAAS normalizes
// them so the shape's circumscribed xy radius about its centre is 1, where "centre" and "radius" are
// those of the minimum enclosing circle of all layers' vertices — the DVS circumsphere of the paper
// (III-B), so r is that radius in metres. The DVS centre p_W is not that circle's centre but the
// slots' centroid (paas.hpp, decisions.md D44), so where a shape is drawn, and where its origin,
// change nothing. z is in metres and never scales: layers are the downwash slices and their spacing
// must survive any scaling or deformation.
//
// Built-ins (in code, so they need no install path): triangle, square, pentagram, heart, hexagon
// (natural count 7, with a centre slot), diamond4 (natural count 4), frustum (a cone frustum whose
// two slices d_z apart have areas 2:1, so 12 agents split 8 below, 4 above as in the paper).
//
// YAML (util::Yaml, errors name file, key and reason):
//   name: ring                       # optional, defaults to the file path
//   layers:                          # explicit slices ...
//     - z: 0.0                       # metres, default 0
//       polygon: [[x, y], ...]       # outer ring, any orientation; a closing repeat of the first vertex is dropped
//       holes: [[[x, y], ...], ...]  # optional
//   solid:                           # ... or a solid sliced every d_z from its base (exactly one of the two)
//     kind: frustum                  # frustum | prism
//     polygon: [[x, y], ...]         # base cross-section, holes optional as above
//     height: 2.0                    # metres
//     top_scale: 0.5                 # frustum only: top cross-section = base scaled by this about (0, 0)
#include "formation/geometry.hpp"

#include <string>
#include <vector>

namespace dg::util {
class Yaml;
}

namespace dg::formation {

inline constexpr double kDefaultLayerSpacing = 1.0;  // d_z [m]: downwash spacing between layers

struct ShapeLayer {
  double z;       // [m], height of the slice in the shape's frame
  Region region;  // in the shape's own xy units
};

class Shape {
 public:
  // Validates every layer (geometry.hpp's validate) and the whole: at most limits::kMaxLayers, no
  // two identical (same z and rings). Throws FormationError("layer k: <problem>").
  Shape(std::string name, std::vector<ShapeLayer> layers);

  const std::string& name() const { return name_; }
  const std::vector<ShapeLayer>& layers() const { return layers_; }
  const Region& unit_region(std::size_t layer) const { return unit_[layer]; }  // normalized
  const Circle& circumcircle() const { return circle_; }                       // shape units
  Eigen::Vector2d to_shape(const Eigen::Vector2d& unit) const { return circle_.centre + circle_.radius * unit; }

 private:
  std::string name_;
  std::vector<ShapeLayer> layers_;
  std::vector<Region> unit_;
  Circle circle_;
};

const std::vector<std::string>& builtin_shape_names();
Shape builtin_shape(const std::string& name, double d_z = kDefaultLayerSpacing);

// How many slices a solid of `height` has at spacing d_z: t = 0, d_z, 2·d_z, ... <= height. Throws
// FormationError for a bad height or d_z, or more than limits::kMaxLayers slices.
int slice_count(double height, double d_z);
// Slices of a solid whose cross-section at height t is `base` scaled by 1 + (top_scale - 1)·t/height
// about the origin, taken as slice_count says. top_scale = 1 is a prism.
std::vector<ShapeLayer> slice_frustum(const Region& base, double top_scale, double height, double d_z);

// A shape document as described above; geometry errors are reported as ConfigError at their key.
Shape parse_shape(const util::Yaml& doc, double d_z = kDefaultLayerSpacing);
// A built-in name, or else the path of a YAML shape file.
Shape load_shape(const std::string& name_or_path, double d_z = kDefaultLayerSpacing);

}  // namespace dg::formation
