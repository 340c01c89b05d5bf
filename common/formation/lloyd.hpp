#pragma once
// Discrete centroidal Voronoi tessellation of one layer (paper III-A, "Formation Partitioning").
//
// The region is sampled on a fine lattice (about samples_per_agent points per agent, each carrying
// its density ρ times the lattice cell area); a Lloyd step assigns every sample to its nearest
// generator through a uniform bucket grid and moves each generator to the weighted mean of its
// samples. A mean that leaves a non-convex region or falls into a hole is replaced by the nearest
// sample of its own cell, so every point is inside, strictly (samples keep a small margin from the
// boundary), and two generators never coincide. Generators start from a rectangular grid clipped to
// the region (extra grid points nearest the boundary are dropped), once with a grid point on the
// centre and once with the grid shifted by half a spacing. With uniform density the run with the
// larger minimum distance between points wins (r ∝ 1/l_min is the size the swarm flies; the
// shifted grid tends to put two points side by side in a tip on the symmetry axis, the pentagram's
// or the heart's), then the lower energy; with a density the lower energy wins, since crowding is
// then the point. Both phases matter: a symmetric shape seeded symmetrically can settle on a
// symmetric saddle (four points on the diagonals of a diamond), and a square of four needs the
// shifted one.
//
// Energy is the discrete CVT energy E = Σ_q w_q ‖q − g(q)‖² (w_q = ρ(q)·cell area), which the paper's
// objective becomes with the squared distance that makes Lloyd's method its minimizer. The run stops
// when one step lowers E by less than `tolerance`·E, or when no sample changes cell (an exact fixed
// point: tolerance = 0 runs to full convergence), or after max_iterations.
//
// Deterministic: fixed iteration orders, ties to the lower index, no threads.
#include "formation/geometry.hpp"

#include <functional>
#include <optional>

namespace dg::formation {

struct LloydParams {
  int samples_per_agent = 32;  // lattice samples per generator
  int min_samples = 1500;      // floor for small counts, so a few agents still see the shape
  double tolerance = 1e-5;     // relative energy decrease per step below which Lloyd stops
  int max_iterations = 1000;
  // ρ ≥ 0 over the region (make_formation passes the unit-circumradius shape); empty: uniform.
  std::function<double(const Eigen::Vector2d&)> density;
  std::optional<double> grid_offset;  // seed grid phase, 0 or 0.5 (of a spacing); empty: try both
};

struct Cvt {
  std::vector<Eigen::Vector2d> points;  // generators, inside the region
  double energy;                        // discrete CVT energy of `points`
  int iterations;                       // Lloyd steps taken
  double grid_offset;                   // seed grid phase of the run kept
};

// n ≥ 1 generators in `region` (validated by the caller). Throws FormationError if the region is too
// thin to sample n distinct points or the density is negative, non-finite or zero everywhere.
Cvt lloyd(const Region& region, int n, const LloydParams& params = {});

}  // namespace dg::formation
