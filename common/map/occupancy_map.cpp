#include "map/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "limits/limits.hpp"

namespace dg::map {
namespace {

constexpr const char* kFileHeader = "# Octomap OcTree binary file";
constexpr unsigned kTreeDepth = 16;

[[noreturn]] void fail(const std::string& what) { throw MapDecodeError("occupancy map: " + what); }

struct Header {
  std::string id;
  long size = -1;  // nodes
  double resolution = 0.0;
  std::size_t data = 0;  // offset of the node stream
};

// The header exactly as OcTree::writeBinaryConst writes it: the file header line, then '#'
// comments and `id`, `size`, `res` lines up to a `data` line. Anything else is refused, so what
// passes here is read the same way by OctoMap's own tokenizing reader.
Header parse_header(const std::vector<std::uint8_t>& bytes) {
  Header h;
  std::size_t pos = 0;
  bool first = true;
  while (true) {
    std::size_t eol = pos;
    while (eol < bytes.size() && bytes[eol] != '\n') ++eol;
    if (eol == bytes.size()) fail("header without a 'data' line");
    const std::string line(bytes.begin() + long(pos), bytes.begin() + long(eol));
    pos = eol + 1;
    if (first) {
      if (line.rfind(kFileHeader, 0) != 0) fail("not an OctoMap binary tree");
      first = false;
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    if (line == "data") break;
    std::istringstream in(line);
    std::string key, extra;
    in >> key;
    if (key == "id")
      in >> h.id;
    else if (key == "size")
      in >> h.size;
    else if (key == "res")
      in >> h.resolution;
    else
      fail("unknown header line '" + line + "'");
    if (in.fail() || (in >> extra)) fail("malformed header line '" + line + "'");
  }
  if (h.id != "OcTree") fail("tree type '" + h.id + "' is not OcTree");
  if (h.size < 0) fail("header without a node count");
  if (!(h.resolution > 0.0) || !std::isfinite(h.resolution)) fail("header resolution is not > 0");
  h.data = pos;
  return h;
}

// Walks the node stream without building anything: per node 2 bytes, 2 bits per child (1 free
// leaf, 2 occupied leaf, 3 inner node, 0 none), the inner children's nodes following depth first.
bool walk(const std::uint8_t*& p, const std::uint8_t* end, unsigned depth, long& nodes) {
  if (end - p < 2) return false;
  const unsigned bits = unsigned(p[0]) | unsigned(p[1]) << 8;
  p += 2;
  for (unsigned i = 0; i < 8; ++i) nodes += ((bits >> (2 * i)) & 3u) != 0;
  for (unsigned i = 0; i < 8; ++i)
    if (((bits >> (2 * i)) & 3u) == 3u && (depth + 1 >= kTreeDepth || !walk(p, end, depth + 1, nodes))) return false;
  return true;
}

void check_nodes(const std::vector<std::uint8_t>& bytes, const Header& h) {
  const std::uint8_t* p = bytes.data() + h.data;
  const std::uint8_t* end = bytes.data() + bytes.size();
  long nodes = 0;
  if (h.size > 0) {
    nodes = 1;  // the root
    if (!walk(p, end, 0, nodes)) fail("node stream truncated or deeper than the octree");
  }
  if (p != end) fail("trailing bytes after the node stream");
  if (nodes != h.size) fail("header says " + std::to_string(h.size) + " nodes, stream has " + std::to_string(nodes));
}

}  // namespace

std::string grid_problem(const Eigen::AlignedBox3d& bounds, double resolution) {
  if (!bounds.min().allFinite() || !bounds.max().allFinite() || (bounds.max() - bounds.min()).minCoeff() <= 0.0)
    return "bounds must be finite with min < max on every axis";
  if (!(resolution > 0.0) || !std::isfinite(resolution)) return "resolution must be finite and > 0";
  // The octree's keys span 2^16 voxels centred on 0.
  const double reach = resolution * double(1 << (kTreeDepth - 1));
  if (!(bounds.min().array() > -reach).all() || !(bounds.max().array() < reach).all())
    return "bounds exceed the octree's extent of ±" + limits::number(reach) + " m at " + limits::number(resolution) +
           " m voxels";
  // A voxel more per axis than the box spans: the grid starts and ends on whole voxels.
  const Eigen::Array3d voxels = ((bounds.max() - bounds.min()) / resolution).array().floor() + 2.0;
  const std::string at = " voxels at " + limits::number(resolution) + " m";
  if (voxels.maxCoeff() > limits::kMaxGridAxisCells)
    return limits::too_many(voxels.maxCoeff(), limits::kMaxGridAxisCells, "voxels on an axis") + at;
  if (voxels.prod() > double(limits::kMaxGridCells))
    return limits::too_many(voxels.prod(), double(limits::kMaxGridCells), "voxels in all") + at;
  return "";
}

OccupancyMap OccupancyMap::decode(const std::vector<std::uint8_t>& bytes, const Eigen::AlignedBox3d& bounds,
                                  double resolution, double max_distance) {
  if (const std::string why = grid_problem(bounds, resolution); !why.empty()) fail(why);
  if (!(max_distance > 0.0)) fail("max_distance must be > 0");
  const Header header = parse_header(bytes);
  if (!(std::abs(header.resolution - resolution) <= 1e-5 * resolution))
    fail("tree resolution " + std::to_string(header.resolution) + " differs from the message's " +
         std::to_string(resolution));
  check_nodes(bytes, header);

  octomap::OcTree tree(header.resolution);
  // The node stream only: the header is parsed above, and OctoMap's own header reader prints a
  // debug line to stderr on every call in Debian's build.
  std::istringstream in(std::string(bytes.begin() + static_cast<long>(header.data), bytes.end()), std::ios::binary);
  if (header.size > 0 && !tree.readBinaryData(in)) fail("OctoMap could not read the tree");
  if (static_cast<long>(tree.size()) != header.size)
    fail("the tree has " + std::to_string(tree.size()) + " nodes, its header says " + std::to_string(header.size));

  const double res = tree.getResolution();
  octomap::OcTreeKey lo, hi;
  const auto point = [](const Eigen::Vector3d& p) {
    return octomap::point3d(float(p.x()), float(p.y()), float(p.z()));
  };
  if (!tree.coordToKeyChecked(point(bounds.min()), lo) || !tree.coordToKeyChecked(point(bounds.max()), hi))
    fail("bounds exceed the octree's extent");
  OccupancyMap map;
  for (int a = 0; a < 3; ++a) {
    map.grid_.origin[a] = tree.keyToCoord(lo[a]) - 0.5 * res;
    map.grid_.size[a] = int(hi[a]) - int(lo[a]) + 1;
  }
  map.grid_.resolution = res;
  if ((map.grid_.size.array() < 2).any()) fail("bounds span fewer than 2 voxels on an axis");

  map.cells_.assign(std::size_t(map.grid_.cells()), Occupancy::unknown);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const Occupancy state = tree.isNodeOccupied(*it) ? Occupancy::occupied : Occupancy::free;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    // A pruned leaf covers a cube of 2^k voxels per axis: fill its part inside the bounds.
    Eigen::Vector3i first, last;
    for (int a = 0; a < 3; ++a) {
      first[a] = std::max(int(tree.coordToKey(c(a) - half + 0.5 * res)), int(lo[a])) - int(lo[a]);
      last[a] = std::min(int(tree.coordToKey(c(a) + half - 0.5 * res)), int(hi[a])) - int(lo[a]);
    }
    for (int z = first.z(); z <= last.z(); ++z)
      for (int y = first.y(); y <= last.y(); ++y)
        for (int x = first.x(); x <= last.x(); ++x) map.cells_[std::size_t(map.grid_.index({x, y, z}))] = state;
  }
  map.bounds_ = bounds;
  std::vector<std::uint8_t> occupied(map.cells_.size());
  bool any = false;
  for (std::size_t i = 0; i < occupied.size(); ++i) any |= occupied[i] = map.cells_[i] == Occupancy::occupied;
  if (any)
    map.field_.compute(map.grid_, occupied, max_distance);
  else
    map.field_.clear(map.grid_, max_distance);
  return map;
}

Occupancy OccupancyMap::occupancy(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i c = grid_.cell(p);
  return grid_.contains(c) ? cells_[std::size_t(grid_.index(c))] : Occupancy::unknown;
}

std::vector<Eigen::Vector3d> OccupancyMap::occupied_centres() const {
  std::vector<Eigen::Vector3d> out;
  std::size_t i = 0;
  for (int z = 0; z < grid_.size.z(); ++z)
    for (int y = 0; y < grid_.size.y(); ++y)
      for (int x = 0; x < grid_.size.x(); ++x, ++i)
        if (cells_[i] == Occupancy::occupied) out.push_back(grid_.center({x, y, z}));
  return out;
}

}  // namespace dg::map
