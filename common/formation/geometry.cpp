#include "formation/geometry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <string>

#include "limits/limits.hpp"

namespace dg::formation {
namespace {

using Eigen::Vector2d;

double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Sign of the turn a -> b -> c: +1 left, -1 right, 0 collinear.
int orientation(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  const double v = cross(b - a, c - a);
  return (v > 0) - (v < 0);
}

bool on_segment(const Vector2d& a, const Vector2d& b, const Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share at least one point (touching counts).
bool segments_meet(const Vector2d& a, const Vector2d& b, const Vector2d& c, const Vector2d& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) || (o3 == 0 && on_segment(c, d, a)) ||
         (o4 == 0 && on_segment(c, d, b));
}

double segment_distance(const Vector2d& a, const Vector2d& b, const Vector2d& p) {
  const Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

template <class F>
void for_each_edge(const Region& region, F&& f) {
  auto ring_edges = [&](const Ring& ring) {
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) f(ring[j], ring[i]);
  };
  ring_edges(region.outer);
  for (const Ring& hole : region.holes) ring_edges(hole);
}

bool lex_less(const Vector2d& p, const Vector2d& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); }

// An edge of a region: ring[index] -> ring[index + 1] of a ring of `size` vertices; lo and hi are its
// ends in the sweep's order (x, then y).
struct Edge {
  std::size_t ring, index, size;
  Vector2d a, b, lo, hi;
};

// Whether two edges meet where they must not: edges of one ring that share a vertex may meet there
// only (not fold back onto each other), any other two not at all (touching counts).
bool conflict(const Edge& p, const Edge& q) {
  const bool next = p.ring == q.ring && q.index == (p.index + 1) % p.size;
  const bool prev = p.ring == q.ring && p.index == (q.index + 1) % p.size;
  if (!next && !prev) return segments_meet(p.a, p.b, q.a, q.b);
  const Vector2d& o = next ? p.b : p.a;
  const Vector2d u = (next ? p.a : p.b) - o, w = (next ? q.b : q.a) - o;
  return cross(u, w) == 0 && u.dot(w) > 0;
}

// The order in y of two edges the sweep holds at once, just past the sweep's position: the edge
// whose left end came later lies on that end's side of the other's line or, with that end on the
// line, on its right end's side. It holds while no two held edges cross, which the sweep ensures by
// stopping at the first conflict. Collinear edges overlap (a conflict the sweep reports); the index
// keeps their order strict.
struct Below {
  const std::vector<Edge>* edges;
  bool operator()(std::size_t i, std::size_t j) const {
    if (i == j) return false;
    const Edge &a = (*edges)[i], &b = (*edges)[j];
    const bool a_first = !lex_less(b.lo, a.lo);
    const Edge &first = a_first ? a : b, &later = a_first ? b : a;
    int side = later.lo == first.lo ? 0 : orientation(first.lo, first.hi, later.lo);
    if (side == 0) side = orientation(first.lo, first.hi, later.hi);
    if (side == 0) return i < j;
    return a_first ? side > 0 : side < 0;  // side > 0: `later` lies above `first`
  }
};

// Two edges in conflict, or nothing: Shamos–Hoey's sweep in O(E log E). A vertical line sweeps the
// edges' ends in order, holding the edges it crosses sorted in y; the first place two edges meet lies
// between two that were next to each other in that order before it, so each edge is tested only
// against its neighbours when it is added and the two around it when it is removed. Vertices are
// checked distinct first, so each event point is one vertex with its two edges.
std::optional<std::pair<std::size_t, std::size_t>> find_conflict(const std::vector<Edge>& edges) {
  std::vector<std::size_t> order(edges.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return lex_less(edges[i].a, edges[j].a); });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (edges[order[k - 1]].a == edges[order[k]].a) return std::pair(order[k - 1], order[k]);

  struct Event {
    Vector2d at;
    bool add;  // else remove: at one point removals go first
    std::size_t edge;
  };
  std::vector<Event> events;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    events.push_back({edges[i].lo, true, i});
    events.push_back({edges[i].hi, false, i});
  }
  std::sort(events.begin(), events.end(), [](const Event& e, const Event& f) {
    if (e.at != f.at) return lex_less(e.at, f.at);
    return e.add != f.add ? f.add : e.edge < f.edge;
  });
  std::set<std::size_t, Below> held(Below{&edges});
  std::vector<std::set<std::size_t, Below>::iterator> where(edges.size());
  for (const Event& e : events) {
    if (!e.add) {
      const auto it = where[e.edge];
      const auto after = std::next(it);
      if (it != held.begin() && after != held.end() && conflict(edges[*std::prev(it)], edges[*after]))
        return std::pair(*std::prev(it), *after);
      held.erase(it);
      continue;
    }
    const auto it = held.insert(e.edge).first;
    where[e.edge] = it;
    if (it != held.begin() && conflict(edges[*std::prev(it)], edges[e.edge])) return std::pair(*std::prev(it), e.edge);
    if (std::next(it) != held.end() && conflict(edges[e.edge], edges[*std::next(it)]))
      return std::pair(e.edge, *std::next(it));
  }
  return std::nullopt;
}

std::string ring_name(std::size_t ring) { return ring == 0 ? "outer ring" : "hole " + std::to_string(ring - 1); }

void validate_ring(const Ring& ring, std::size_t r) {
  if (ring.size() < 3)
    throw FormationError(ring_name(r) + ": needs at least 3 vertices, has " + std::to_string(ring.size()));
  if (ring.size() > static_cast<std::size_t>(limits::kMaxVertices))
    throw FormationError(ring_name(r) + ": " + limits::too_many(double(ring.size()), limits::kMaxVertices, "vertices"));
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (!ring[i].allFinite()) throw FormationError(ring_name(r) + ": vertex " + std::to_string(i) + " is not finite");
    for (int axis = 0; axis < 2; ++axis)
      if (!limits::within(ring[i][axis], limits::kMaxShapeCoordinate))
        throw FormationError(ring_name(r) + ": " +
                             limits::outside("vertex " + std::to_string(i) + (axis ? ".y" : ".x"), ring[i][axis],
                                             limits::kMaxShapeCoordinate, "shape units"));
  }
  // All vertices on one line (or one point): nothing else can be said about such a ring.
  std::size_t far = 0;
  for (std::size_t i = 1; i < ring.size(); ++i)
    if ((ring[i] - ring[0]).squaredNorm() > (ring[far] - ring[0]).squaredNorm()) far = i;
  const Vector2d axis = ring[far] - ring[0];
  bool flat = true;
  for (const Vector2d& p : ring) flat = flat && std::abs(cross(axis, p - ring[0])) <= 1e-12 * axis.squaredNorm();
  if (flat) throw FormationError(ring_name(r) + ": zero area (degenerate polygon)");
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ring[i] == ring[(i + 1) % ring.size()])
      throw FormationError(ring_name(r) + ": vertex " + std::to_string(i) + " repeats the next one");
}

}  // namespace

double signed_area(const Ring& ring) {
  double a = 0;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) a += cross(ring[j], ring[i]);
  return 0.5 * a;
}

double area(const Region& region) {
  double a = std::abs(signed_area(region.outer));
  for (const Ring& hole : region.holes) a -= std::abs(signed_area(hole));
  return a;
}

bool contains(const Region& region, const Vector2d& p) {
  bool inside = false;
  for_each_edge(region, [&](const Vector2d& a, const Vector2d& b) {
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  });
  return inside;
}

double boundary_distance(const Region& region, const Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for_each_edge(region, [&](const Vector2d& a, const Vector2d& b) { d = std::min(d, segment_distance(a, b, p)); });
  return d;
}

void validate(const Region& region) {
  if (region.holes.size() > static_cast<std::size_t>(limits::kMaxHoles))
    throw FormationError(limits::too_many(double(region.holes.size()), limits::kMaxHoles, "holes"));
  std::vector<const Ring*> rings{&region.outer};
  for (const Ring& hole : region.holes) rings.push_back(&hole);
  for (std::size_t r = 0; r < rings.size(); ++r) validate_ring(*rings[r], r);

  std::vector<Edge> edges;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = *rings[r];
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vector2d &a = ring[i], &b = ring[(i + 1) % ring.size()];
      edges.push_back({r, i, ring.size(), a, b, lex_less(a, b) ? a : b, lex_less(a, b) ? b : a});
    }
  }
  if (auto pair = find_conflict(edges)) {
    const Edge &p = edges[std::min(pair->first, pair->second)], &q = edges[std::max(pair->first, pair->second)];
    throw FormationError(p.ring == q.ring ? ring_name(p.ring) + ": self-intersecting (edges " +
                                                std::to_string(p.index) + " and " + std::to_string(q.index) + " meet)"
                                          : ring_name(p.ring) + " and " + ring_name(q.ring) + " intersect");
  }
  const Region outer_only{region.outer, {}};
  for (std::size_t h = 0; h < region.holes.size(); ++h) {
    if (!contains(outer_only, region.holes[h][0]))
      throw FormationError(ring_name(h + 1) + ": lies outside the outer ring");
    for (std::size_t k = 0; k < region.holes.size(); ++k)
      if (k != h && contains(Region{region.holes[k], {}}, region.holes[h][0]))
        throw FormationError(ring_name(h + 1) + ": lies inside " + ring_name(k + 1));
  }
  // A sliver (a strip 1 x 1e-9, or a ring of hair-thin wall) has room for no lattice PAAS could sample.
  Eigen::AlignedBox2d box;
  for (const Vector2d& p : region.outer) box.extend(p);
  const double ratio = area(region) / box.diagonal().squaredNorm();
  if (!(ratio >= limits::kMinAreaRatio))
    throw FormationError("a sliver: its area is " + limits::number(ratio) +
                         " of its bounding box's diagonal squared, below the limit of " +
                         limits::number(limits::kMinAreaRatio));
}

std::vector<Vector2d> lattice_points(const Region& region, double h, double offset, double margin) {
  Eigen::AlignedBox2d box;
  for (const Vector2d& p : region.outer) box.extend(p);
  const Vector2d c = box.center();
  auto index_range = [&](double lo, double hi, double origin) {  // lattice indices with lo < x < hi
    return std::pair<long, long>(static_cast<long>(std::floor((lo - origin) / h - offset)) + 1,
                                 static_cast<long>(std::ceil((hi - origin) / h - offset)) - 1);
  };
  std::vector<Vector2d> out;
  std::vector<double> xs;
  std::vector<std::pair<double, double>> near;  // x-intervals within `margin` of an edge
  const auto [j0, j1] = index_range(box.min().y(), box.max().y(), c.y());
  for (long j = j0; j <= j1; ++j) {
    const double y = c.y() + (j + offset) * h;
    xs.clear();
    near.clear();
    for_each_edge(region, [&](const Vector2d& a, const Vector2d& b) {
      if ((a.y() > y) != (b.y() > y)) xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
      if (std::min(a.y(), b.y()) > y + margin || std::max(a.y(), b.y()) < y - margin) return;
      double t0 = 0, t1 = 1;  // the part of the edge inside the slab |y' - y| <= margin
      if (a.y() != b.y()) {
        t0 = std::clamp((y - margin - a.y()) / (b.y() - a.y()), 0.0, 1.0);
        t1 = std::clamp((y + margin - a.y()) / (b.y() - a.y()), 0.0, 1.0);
      }
      const double x0 = a.x() + t0 * (b.x() - a.x()), x1 = a.x() + t1 * (b.x() - a.x());
      near.emplace_back(std::min(x0, x1) - margin, std::max(x0, x1) + margin);
    });
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const auto [i0, i1] = index_range(xs[k], xs[k + 1], c.x());
      for (long i = i0; i <= i1; ++i) {
        const double x = c.x() + (i + offset) * h;
        bool clear = true;
        for (const auto& [lo, hi] : near) clear = clear && (x < lo || x > hi);
        if (clear) out.emplace_back(x, y);
      }
    }
  }
  return out;
}

Circle min_enclosing_circle(const std::vector<Vector2d>& points) {
  if (points.empty()) throw FormationError("min_enclosing_circle: no points");
  // Welzl's expected linear time needs a random order; a fixed seed keeps the result reproducible.
  std::vector<Vector2d> p = points;
  std::mt19937 rng(12345);
  for (std::size_t i = p.size(); i > 1; --i) std::swap(p[i - 1], p[rng() % i]);

  auto inside = [](const Circle& c, const Vector2d& q) { return (q - c.centre).norm() <= c.radius * (1 + 1e-12); };
  auto diameter = [](const Vector2d& a, const Vector2d& b) { return Circle{0.5 * (a + b), 0.5 * (a - b).norm()}; };
  auto circumcircle = [&](const Vector2d& a, const Vector2d& b, const Vector2d& q) {
    const Vector2d u = b - a, w = q - a;
    const double d = 2 * cross(u, w);
    if (d == 0) {  // collinear: the two farthest points span the circle
      Circle best = diameter(a, b);
      for (const Circle& c : {diameter(a, q), diameter(b, q)})
        if (c.radius > best.radius) best = c;
      return best;
    }
    const Vector2d o(w.y() * u.squaredNorm() - u.y() * w.squaredNorm(),
                     u.x() * w.squaredNorm() - w.x() * u.squaredNorm());
    return Circle{a + o / d, (o / d).norm()};
  };
  Circle c{p[0], 0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (inside(c, p[i])) continue;
    c = {p[i], 0};
    for (std::size_t j = 0; j < i; ++j) {
      if (inside(c, p[j])) continue;
      c = diameter(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!inside(c, p[k])) c = circumcircle(p[i], p[j], p[k]);
    }
  }
  return c;
}

}  // namespace dg::formation
