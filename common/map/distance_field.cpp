#include "map/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dg::map {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kMaxAxis = 4096;
constexpr int kTile = 16;  // lines transformed together, see envelopes()

// Scratch of the 1-D transforms for lines of up to n cells.
struct Scratch {
  explicit Scratch(int n) : f(n), fv(n), tile(kTile * std::size_t(n)), h(n), z(n + 1), half_inv(n), v(n) {
    for (int m = 1; m < n; ++m) half_inv[m] = 0.5 / m;
  }
  std::vector<float> f, fv, tile;
  std::vector<double> h, z, half_inv;
  std::vector<int> v;
};

// In place on the strided line d[0], d[s], ...: d[q] <- min_p (q - p)² + d[p], exactly where
// that is below `far`, as the lower envelope of the parabolas rooted at the entries below `far`
// (Felzenszwalb–Huttenlocher, O(n)); entries at or above `far` stay at or above it. The stack is
// in double: a parabola intersection lies at least 1 / 2n from any integer it is not equal to,
// which float's 24 bits cannot resolve on lines of thousands of cells.
// Returns whether the line had an entry below `far` (else it is left as it was).
bool envelope(float* d, long s, int n, float far, Scratch& w) {
  const double* __restrict half_inv = w.half_inv.data();
  double* __restrict h = w.h.data();
  double* __restrict z = w.z.data();
  float* __restrict fv = w.fv.data();
  int* __restrict v = w.v.data();
  int q = 0;
  while (q < n && d[q * s] >= far) ++q;
  if (q == n) return false;  // no site: at or above `far` throughout already
  // Stack of the parabolas of the envelope: root v, h = f + v², fv = f, and z the left end of
  // the interval where it is lowest (-inf for the first, which also ends the pops below).
  int k = 0;
  v[0] = q;
  fv[0] = d[q * s];
  h[0] = double(fv[0]) + double(q) * q;
  z[0] = -std::numeric_limits<double>::infinity();
  for (++q; q < n; ++q) {
    const float fq = d[q * s];
    if (fq >= far) continue;
    const double hq = double(fq) + double(q) * q;
    double x;
    while ((x = (hq - h[k]) * half_inv[q - v[k]]) <= z[k]) --k;
    ++k;
    v[k] = q;
    h[k] = hq;
    fv[k] = fq;
    z[k] = x;
  }
  z[k + 1] = std::numeric_limits<double>::infinity();
  int j = 0;
  for (q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const float dq = float(q - v[j]);
    d[q * s] = dq * dq + fv[j];
  }
  return true;
}

// The same minimum by a search around each cell, stopped once (q - p)² exceeds the best value
// found: O(n · distance), cheaper than the envelope where distances are a cell or two.
void nearby(float* d, long s, int n, Scratch& w) {
  float* __restrict f = w.f.data();
  for (int q = 0; q < n; ++q) f[q] = d[q * s];
  for (int q = 0; q < n; ++q) {
    float best = f[q];
    for (int r = 1; float(r) * float(r) < best && (q - r >= 0 || q + r < n); ++r) {
      const float r2 = float(r) * float(r);
      if (q - r >= 0) best = std::min(best, r2 + f[q - r]);
      if (q + r < n) best = std::min(best, r2 + f[q + r]);
    }
    d[q * s] = best;
  }
}

// Squared distance along x, in cells, to the nearest cell with occupied == to_occupied; inf where
// the row has none. `count` holds the occupied cells of each row, so uniform rows are filled.
void x_pass(const GridGeometry& g, const std::vector<std::uint8_t>& occupied, bool to_occupied,
            const std::vector<int>& count, std::vector<float>& d) {
  constexpr int kNoSite = 1 << 24;  // a run length no row reaches
  const int nx = g.size.x();
  d.resize(occupied.size());
  std::vector<int> left_run(static_cast<std::size_t>(nx));
  int* __restrict left = left_run.data();
  for (std::size_t row = 0; row < count.size(); ++row) {
    const std::uint8_t* __restrict in = &occupied[row * nx];
    float* __restrict out = &d[row * nx];
    const int sites = to_occupied ? count[row] : nx - count[row];
    if (sites == 0 || sites == nx) {
      std::fill(out, out + nx, sites ? 0.f : kInf);
      continue;
    }
    // Integer runs: the sweeps are chains of dependent adds, 1 cycle each instead of 4 in float.
    int run = kNoSite;
    for (int x = 0; x < nx; ++x) left[x] = run = (in[x] != 0) == to_occupied ? 0 : run + 1;
    run = kNoSite;
    for (int x = nx - 1; x >= 0; --x) {
      run = (in[x] != 0) == to_occupied ? 0 : run + 1;
      const int m = std::min(left[x], run);
      out[x] = m >= kNoSite ? kInf : float(m) * float(m);
    }
  }
}

// Occupied cells per row along x: uniform rows need no sweep.
std::vector<int> row_counts(const GridGeometry& g, const std::vector<std::uint8_t>& occupied) {
  const int nx = g.size.x();
  std::vector<int> count(std::size_t(g.size.y()) * g.size.z());
  for (std::size_t row = 0; row < count.size(); ++row) {
    int n = 0;
    for (int x = 0; x < nx; ++x) n += occupied[row * nx + x] != 0;
    count[row] = n;
  }
  return count;
}

// envelope() on the `lines` lines d[k], d[k + s], … (k = 0 … lines - 1) of n cells, a tile of
// kTile neighbouring lines at a time: copied out, each then transformed contiguously, copied back.
// Gathering kTile adjacent floats per cell reads whole cache lines, where walking one line with a
// stride of a plane (z) would miss the cache at every cell.
void envelopes(float* d, int lines, long s, int n, float far, Scratch& w) {
  float* tile = w.tile.data();
  for (int k0 = 0; k0 < lines; k0 += kTile) {
    const int m = std::min(kTile, lines - k0);
    for (int q = 0; q < n; ++q)
      for (int b = 0; b < m; ++b) tile[b * n + q] = d[k0 + b + q * s];
    bool changed = false;
    for (int b = 0; b < m; ++b) changed = envelope(&tile[b * n], 1, n, far, w) || changed;
    if (!changed) continue;
    for (int q = 0; q < n; ++q)
      for (int b = 0; b < m; ++b) d[k0 + b + q * s] = tile[b * n + q];
  }
}

// Squared distance to the nearest occupied centre, exact below `far` (cells²): an entry beyond it
// cannot root a parabola that matters, and skipping those makes lines far from everything cheap.
void outside_edt(const GridGeometry& g, const std::vector<std::uint8_t>& occupied, const std::vector<int>& count,
                 float far, Scratch& w, std::vector<float>& d) {
  const int nx = g.size.x(), ny = g.size.y(), nz = g.size.z();
  const std::size_t plane = std::size_t(nx) * ny;
  x_pass(g, occupied, true, count, d);
  for (int z = 0; z < nz; ++z) {
    const auto rows = count.begin() + std::ptrdiff_t(ny) * z;
    if (std::any_of(rows, rows + ny, [](int c) { return c > 0; })) envelopes(&d[plane * z], nx, nx, ny, far, w);
  }
  envelopes(d.data(), int(plane), long(plane), nz, far, w);
}

// Whether some occupied cell has all its face neighbours in the grid occupied.
bool has_interior(const GridGeometry& g, const std::vector<std::uint8_t>& occupied, const std::vector<int>& count) {
  const int nx = g.size.x(), ny = g.size.y(), nz = g.size.z();
  const long step[3] = {1, nx, long(nx) * ny};
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      if (!count[y + std::size_t(ny) * z]) continue;
      for (int x = 0; x < nx; ++x) {
        const long i = g.index({x, y, z});
        if (!occupied[std::size_t(i)]) continue;
        const int c[3] = {x, y, z};
        bool interior = true;
        for (int a = 0; a < 3 && interior; ++a)
          interior = (c[a] == 0 || occupied[std::size_t(i - step[a])]) &&
                     (c[a] == g.size[a] - 1 || occupied[std::size_t(i + step[a])]);
        if (interior) return true;
      }
    }
  return false;
}

// Squared distance to the nearest free centre, exact at occupied cells (0 elsewhere). Maps built
// from range data hold surfaces a cell or two thick, so usually every occupied cell has a free face
// neighbour, which makes its distance exactly 1. Otherwise the separable transform, by bounded
// searches, skipping lines along y or z without an occupied cell (they are 0 throughout).
// Returns false, leaving d as it was, when there is no interior: then every distance is 1.
bool inside_edt(const GridGeometry& g, const std::vector<std::uint8_t>& occupied, const std::vector<int>& count,
                Scratch& w, std::vector<float>& d) {
  if (!has_interior(g, occupied, count)) return false;
  const int nx = g.size.x(), ny = g.size.y(), nz = g.size.z();
  const std::size_t plane = std::size_t(nx) * ny;
  x_pass(g, occupied, false, count, d);
  std::vector<std::uint8_t> line_y(std::size_t(nx) * nz, 0), line_z(plane, 0);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      const std::uint8_t* __restrict row = &occupied[std::size_t(nx) * (y + std::size_t(ny) * z)];
      std::uint8_t* __restrict ly = &line_y[std::size_t(nx) * z];
      std::uint8_t* __restrict lz = &line_z[std::size_t(nx) * y];
      for (int x = 0; x < nx; ++x) {
        ly[x] |= row[x];
        lz[x] |= row[x];
      }
    }
  for (int z = 0; z < nz; ++z)
    for (int x = 0; x < nx; ++x)
      if (line_y[x + std::size_t(nx) * z]) nearby(&d[x + plane * z], nx, ny, w);
  for (std::size_t xy = 0; xy < plane; ++xy)
    if (line_z[xy]) nearby(&d[xy], long(plane), nz, w);
  return true;
}

}  // namespace

void DistanceField::compute(const GridGeometry& grid, const std::vector<std::uint8_t>& occupied, double max_distance) {
  if ((grid.size.array() < 2).any() || (grid.size.array() > kMaxAxis).any() || !(grid.resolution > 0.0))
    throw std::invalid_argument("distance field: grid needs 2 to 4096 cells per axis and resolution > 0");
  if (occupied.size() != std::size_t(grid.cells()))
    throw std::invalid_argument("distance field: occupancy size does not match the grid");
  if (!(max_distance > 0.0)) throw std::invalid_argument("distance field: max_distance must be > 0");
  grid_ = grid;
  max_distance_ = max_distance;
  const std::vector<int> count = row_counts(grid, occupied);
  Scratch w(std::max(grid.size.y(), grid.size.z()));
  const double cap_cells = max_distance / grid.resolution;
  outside_edt(grid, occupied, count, float(cap_cells * cap_cells) + 1.f, w, outside_);
  const bool interior = inside_edt(grid, occupied, count, w, inside_);

  // Squared distances are integers: res * sqrt from a table, up to past the clamp or 2^16.
  const float res = float(grid.resolution), cap = float(max_distance);
  root_.resize(std::size_t(std::min((cap_cells + 1.0) * (cap_cells + 1.0) + 1.0, 65536.0)));
  for (std::size_t i = 0; i < root_.size(); ++i) root_[i] = res * std::sqrt(float(i));
  const float table = float(root_.size());
  const auto root = [&](float sq) { return sq < table ? root_[int(sq)] : res * std::sqrt(sq); };
  value_.resize(occupied.size());
  for (std::size_t i = 0; i < value_.size(); ++i)
    value_[i] =
        occupied[i] ? -std::min(interior ? root(inside_[i]) - res : 0.f, cap) : std::min(root(outside_[i]), cap);
}

void DistanceField::clear(const GridGeometry& grid, double max_distance) {
  if (!(max_distance > 0.0)) throw std::invalid_argument("distance field: max_distance must be > 0");
  grid_ = grid;
  max_distance_ = max_distance;
  value_.clear();
}

double DistanceField::distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  if (gradient) gradient->setZero();
  if (value_.empty() || !grid_.box().contains(p)) return max_distance_;
  // Continuous index of cell centres, clamped so the half cell at the border reads the border value.
  Eigen::Vector3i c0;
  Eigen::Vector3d t;
  Eigen::Vector3d slope;  // d t / d p per axis: 0 where clamped
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - grid_.origin[a]) / grid_.resolution - 0.5;
    const double hi = grid_.size[a] - 1;
    const double uc = std::clamp(u, 0.0, hi);
    c0[a] = std::min(int(uc), grid_.size[a] - 2);
    t[a] = uc - c0[a];
    slope[a] = (u == uc) ? 1.0 / grid_.resolution : 0.0;
  }
  double v[2][2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) v[dx][dy][dz] = at(c0 + Eigen::Vector3i(dx, dy, dz));
  // Interpolate along x, then y, then z, keeping the partial derivatives.
  double vx[2][2], dvx[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy) {
      vx[dy][dz] = v[0][dy][dz] + t.x() * (v[1][dy][dz] - v[0][dy][dz]);
      dvx[dy][dz] = v[1][dy][dz] - v[0][dy][dz];
    }
  double vy[2], dvy_dx[2], dvy_dy[2];
  for (int dz = 0; dz < 2; ++dz) {
    vy[dz] = vx[0][dz] + t.y() * (vx[1][dz] - vx[0][dz]);
    dvy_dx[dz] = dvx[0][dz] + t.y() * (dvx[1][dz] - dvx[0][dz]);
    dvy_dy[dz] = vx[1][dz] - vx[0][dz];
  }
  const double value = vy[0] + t.z() * (vy[1] - vy[0]);
  if (gradient) {
    *gradient = Eigen::Vector3d(dvy_dx[0] + t.z() * (dvy_dx[1] - dvy_dx[0]),
                                dvy_dy[0] + t.z() * (dvy_dy[1] - dvy_dy[0]), vy[1] - vy[0])
                    .cwiseProduct(slope);
  }
  return value;
}

}  // namespace dg::map
