#include "formation/shape.hpp"

#include "limits/limits.hpp"
#include "util/yaml.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace dg::formation {
namespace {

using Eigen::Vector2d;

Ring regular_polygon(int sides, double phase) {
  Ring ring;
  for (int k = 0; k < sides; ++k) {
    const double a = phase + 2 * M_PI * k / sides;
    ring.emplace_back(std::cos(a), std::sin(a));
  }
  return ring;
}

Ring pentagram() {
  const double inner = std::cos(0.4 * M_PI) / std::cos(0.2 * M_PI);  // ratio of the {5/2} star
  Ring ring;
  for (int k = 0; k < 10; ++k) {
    const double a = 0.5 * M_PI + M_PI * k / 5, rho = k % 2 ? inner : 1.0;
    ring.emplace_back(rho * std::cos(a), rho * std::sin(a));
  }
  return ring;
}

Ring heart() {  // the classic 16 sin^3 t heart curve; the notch at the top is a genuine concavity
  Ring ring;
  const int samples = 96;
  for (int k = 0; k < samples; ++k) {
    const double t = 2 * M_PI * k / samples;
    const double s = std::sin(t);
    ring.emplace_back(16 * s * s * s, 13 * std::cos(t) - 5 * std::cos(2 * t) - 2 * std::cos(3 * t) - std::cos(4 * t));
  }
  return ring;
}

std::string builtin_list() {
  std::string list;
  for (const std::string& n : builtin_shape_names()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::vector<ShapeLayer> flat(Ring outer) { return {ShapeLayer{0.0, Region{std::move(outer), {}}}}; }

Ring scaled(const Ring& ring, double k) {
  Ring out;
  for (const Vector2d& p : ring) out.push_back(k * p);
  return out;
}

Ring parse_ring(const util::Yaml& y) {
  // One entry beyond the limit may be the closing repeat, dropped below; validate() counts the rest.
  if (y.size() > limits::kMaxVertices + 1u)
    y.fail(limits::too_many(double(y.size()), limits::kMaxVertices, "vertices"));
  Ring ring;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const std::vector<double> xy = y.at(i).as<std::vector<double>>();
    if (xy.size() != 2) y.at(i).fail("expected a point [x, y]");
    ring.emplace_back(xy[0], xy[1]);
  }
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  return ring;
}

Region parse_region(const util::Yaml& y) {
  Region region{parse_ring(y["polygon"]), {}};
  if (y.has("holes"))
    for (std::size_t h = 0, n = y["holes"].size_at_most(limits::kMaxHoles, "holes"); h < n; ++h)
      region.holes.push_back(parse_ring(y["holes"].at(h)));
  try {
    validate(region);
  } catch (const FormationError& e) {
    y.fail(e.what());
  }
  return region;
}

bool identical(const ShapeLayer& a, const ShapeLayer& b) {
  return a.z == b.z && a.region.outer == b.region.outer && a.region.holes == b.region.holes;
}

// Re-raises a Shape construction error at the key that produced it.
Shape make_shape(std::string name, std::vector<ShapeLayer> layers, const util::Yaml& where) {
  try {
    return Shape(std::move(name), std::move(layers));
  } catch (const FormationError& e) {
    where.fail(e.what());
  }
}

}  // namespace

Shape::Shape(std::string name, std::vector<ShapeLayer> layers) : name_(std::move(name)), layers_(std::move(layers)) {
  if (layers_.empty()) throw FormationError("shape '" + name_ + "' has no layers");
  if (layers_.size() > static_cast<std::size_t>(limits::kMaxLayers))
    throw FormationError(limits::too_many(double(layers_.size()), limits::kMaxLayers, "layers"));
  std::vector<Vector2d> vertices;
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    try {
      if (!std::isfinite(layers_[k].z)) throw FormationError("z is not finite");
      validate(layers_[k].region);
    } catch (const FormationError& e) {
      throw FormationError("layer " + std::to_string(k) + ": " + e.what());
    }
    vertices.insert(vertices.end(), layers_[k].region.outer.begin(), layers_[k].region.outer.end());
    for (std::size_t j = 0; j < k; ++j)
      if (identical(layers_[j], layers_[k]))
        throw FormationError("layers " + std::to_string(j) + " and " + std::to_string(k) +
                             " are identical (same z and rings): their slots would coincide");
  }
  circle_ = min_enclosing_circle(vertices);
  auto unit = [&](const Ring& ring) {
    Ring out;
    for (const Vector2d& p : ring) out.push_back((p - circle_.centre) / circle_.radius);
    return out;
  };
  for (const ShapeLayer& layer : layers_) {
    Region u{unit(layer.region.outer), {}};
    for (const Ring& hole : layer.region.holes) u.holes.push_back(unit(hole));
    unit_.push_back(std::move(u));
  }
}

const std::vector<std::string>& builtin_shape_names() {
  static const std::vector<std::string> names{"triangle", "square",   "pentagram", "heart",
                                              "hexagon",  "diamond4", "frustum"};
  return names;
}

Shape builtin_shape(const std::string& name, double d_z) {
  if (name == "triangle") return Shape(name, flat(regular_polygon(3, 0.5 * M_PI)));
  if (name == "square") return Shape(name, flat(regular_polygon(4, 0.25 * M_PI)));
  if (name == "pentagram") return Shape(name, flat(pentagram()));
  if (name == "heart") return Shape(name, flat(heart()));
  if (name == "hexagon") return Shape(name, flat(regular_polygon(6, 0.0)));
  if (name == "diamond4") return Shape(name, flat(regular_polygon(4, 0.0)));
  if (name == "frustum")
    return Shape(name, slice_frustum(Region{regular_polygon(64, 0.0), {}}, std::sqrt(0.5), d_z, d_z));
  throw FormationError("unknown built-in shape '" + name + "' (built-ins: " + builtin_list() + ")");
}

int slice_count(double height, double d_z) {
  if (!(d_z > 0) || !std::isfinite(d_z)) throw FormationError("layer spacing d_z must be > 0");
  if (!(height >= 0) || !std::isfinite(height)) throw FormationError("height must be >= 0");
  const double slices = std::floor(height / d_z * (1 + 1e-12)) + 1;
  if (slices > limits::kMaxLayers)
    throw FormationError("height " + limits::number(height) + " m at d_z = " + limits::number(d_z) + " m gives " +
                         limits::too_many(slices, limits::kMaxLayers, "layers"));
  return static_cast<int>(slices);
}

std::vector<ShapeLayer> slice_frustum(const Region& base, double top_scale, double height, double d_z) {
  const int slices = slice_count(height, d_z);
  if (!(top_scale >= 0) || !std::isfinite(top_scale)) throw FormationError("top_scale must be >= 0");
  std::vector<ShapeLayer> layers;
  for (int k = 0; k < slices; ++k) {
    const double t = k * d_z, s = height > 0 ? 1 + (top_scale - 1) * t / height : 1.0;
    Region r{scaled(base.outer, s), {}};
    for (const Ring& hole : base.holes) r.holes.push_back(scaled(hole, s));
    layers.push_back({t, std::move(r)});
  }
  return layers;
}

Shape parse_shape(const util::Yaml& doc, double d_z) {
  doc.only_keys({"name", "layers", "solid"});
  const std::string name = doc.get<std::string>("name", doc.file());
  if (doc.has("layers") == doc.has("solid")) doc.fail("needs exactly one of 'layers' or 'solid'");
  if (doc.has("layers")) {
    const util::Yaml list = doc["layers"];
    std::vector<ShapeLayer> layers;
    for (std::size_t k = 0, n = list.size_at_most(limits::kMaxLayers, "layers"); k < n; ++k) {
      const util::Yaml y = list.at(k);
      y.only_keys({"z", "polygon", "holes"});
      layers.push_back({y.get<double>("z", 0.0), parse_region(y)});
    }
    return make_shape(name, std::move(layers), list);
  }
  const util::Yaml solid = doc["solid"];
  const std::string kind = solid["kind"].as<std::string>();
  if (kind == "frustum")
    solid.only_keys({"kind", "polygon", "holes", "height", "top_scale"});
  else if (kind == "prism")
    solid.only_keys({"kind", "polygon", "holes", "height"});
  else
    solid["kind"].fail("expected frustum or prism, got '" + kind + "'");
  const double top_scale = kind == "frustum" ? solid["top_scale"].as<double>() : 1.0;
  const util::Yaml height = solid["height"];
  try {
    slice_count(height.as<double>(), d_z);  // before anything is built
  } catch (const FormationError& e) {
    height.fail(e.what());
  }
  try {
    return make_shape(name, slice_frustum(parse_region(solid), top_scale, height.as<double>(), d_z), solid);
  } catch (const FormationError& e) {
    solid.fail(e.what());
  }
}

Shape load_shape(const std::string& name_or_path, double d_z) {
  const auto& names = builtin_shape_names();
  if (std::find(names.begin(), names.end(), name_or_path) != names.end()) return builtin_shape(name_or_path, d_z);
  if (!std::ifstream(name_or_path))
    throw FormationError("'" + name_or_path + "' is neither a built-in shape (" + builtin_list() +
                         ") nor a readable file");
  return parse_shape(util::Yaml::load_file(name_or_path), d_z);
}

}  // namespace dg::formation
