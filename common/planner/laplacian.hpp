#pragma once
// The graph-Laplacian formation cost of the "SF" baseline (Quan et al., ICRA 2022, "Distributed swarm
// trajectory optimization for formation flight in dense environments"), as a penalty term:
//
//   f = |L - L_des|_F^2,   L = I - D^{-1/2} A D^{-1/2},   A_ij = |p_i - p_j|^2 (A_ii = 0),
//   D = diag(d),  d_i = sum_j A_ij,
//
// L the normalized Laplacian of the points p_0 .. p_{n-1}, L_des that of the desired formation offsets.
// f depends on the shape only: translation and rotation leave A unchanged and a uniform scale c
// multiplies A and D by c^2, which cancels in D^{-1/2} A D^{-1/2}. For n = 2 the shape is trivial and
// f = 0. L needs every d_i > 0, i.e. the points not all coincident.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "traj/penalty.hpp"
#include "traj/trajectory.hpp"

namespace dg::planner {

// L of the points p (the L_des of a formation: its offsets). Throws std::invalid_argument unless
// n >= 2 and the points are finite and not all coincident.
Eigen::MatrixXd normalized_laplacian(const std::vector<Eigen::Vector3d>& p);

// f and its gradient with every n x n intermediate kept from one call to the next, so that once it
// has seen n an evaluation allocates nothing. The penalty term evaluates f at every sample; fresh
// matrices each time cost more than the arithmetic above ~50 drones, where glibc hands the freed
// heap top back to the kernel and the next call page-faults it in again.
class LaplacianWorkspace {
 public:
  // f for the points p against desired = L_des, and into *grad when given df/dp_i for every i
  // (n x 3, row i). desired must be n x n, as laplacian_error and the term check. Throws
  // std::invalid_argument as normalized_laplacian.
  double error(const std::vector<Eigen::Vector3d>& p, const Eigen::MatrixXd& desired, Eigen::MatrixX3d* grad);
  // L of the points, valid until the next call. Throws as normalized_laplacian.
  const Eigen::MatrixXd& laplacian(const std::vector<Eigen::Vector3d>& p);

 private:
  void affinity(const std::vector<Eigen::Vector3d>& p);  // A_, d_, s_, ss_, N_

  Eigen::MatrixXd A_, ss_, N_, R_, Rs_, C_;  // n x n; ss_ = s s^T
  Eigen::VectorXd d_, s_, u_;                // n
  Eigen::MatrixX3d P_, CP_;                  // n x 3
};

// f for the points p against desired = L_des (n x n), and df/dp_self into *grad_self when given: the
// agent self moves, the others are fixed. Throws std::invalid_argument as normalized_laplacian, or
// unless 0 <= self < n and desired is finite and n x n.
double laplacian_error(const std::vector<Eigen::Vector3d>& p, int self, const Eigen::MatrixXd& desired,
                       Eigen::Vector3d* grad_self);

// J_sf density weight * f, with p_self the sample's position and the other agents' positions their
// trajectories at the same absolute time (as swarm_term, through motion(): past its end an agent flies
// on at its final velocity). The others move with t, so the term reports dP/dt as well as dP/dp.
// others skips self in desired's index order: agent i < self is others[i], agent i > self is
// others[i - 1], so n = others.size() + 1. Every agent counts in the shape, so an empty trajectory
// throws std::invalid_argument, as do a non-3-D one, bad desired or self (as laplacian_error) and a
// non-positive weight. Evaluating all agents at one point throws as normalized_laplacian does.
traj::PenaltyTerm laplacian_formation_term(std::vector<traj::Trajectory> others, const Eigen::MatrixXd& desired,
                                           int self, std::int64_t t0_ns, double weight);

}  // namespace dg::planner
