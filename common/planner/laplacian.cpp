#include "planner/laplacian.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "planner/terms.hpp"

namespace dg::planner {

namespace {

void check_desired(const Eigen::MatrixXd& desired, Eigen::Index n, int self) {
  if (desired.rows() != n || desired.cols() != n || !desired.allFinite())
    throw std::invalid_argument("laplacian: desired must be a finite n x n matrix, n = number of agents");
  if (self < 0 || self >= n) throw std::invalid_argument("laplacian: self out of range");
}

}  // namespace

// N = D^{-1/2} A D^{-1/2}, so L = I - N, with s_i = d_i^{-1/2} and the degrees d_i. Products land in
// the buffers through noalias(): a product inside a larger expression is evaluated into a fresh
// temporary first.
void LaplacianWorkspace::affinity(const std::vector<Eigen::Vector3d>& p) {
  const Eigen::Index n = static_cast<Eigen::Index>(p.size());
  if (n < 2) throw std::invalid_argument("normalized_laplacian: needs at least 2 points");
  A_.setZero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) A_(i, j) = A_(j, i) = (p[i] - p[j]).squaredNorm();
  d_ = A_.rowwise().sum();
  // A non-finite point makes d non-finite; d_i = 0 only if p_i coincides with every other point.
  if (!d_.allFinite() || !(d_.array() > 0.0).all())
    throw std::invalid_argument("normalized_laplacian: points must be finite and not all coincident");
  s_ = d_.cwiseSqrt().cwiseInverse();
  // s_i s_j rather than D^{-1/2} A D^{-1/2} as products: N comes out exactly symmetric.
  ss_.noalias() = s_ * s_.transpose();
  N_ = A_.cwiseProduct(ss_);
}

const Eigen::MatrixXd& LaplacianWorkspace::laplacian(const std::vector<Eigen::Vector3d>& p) {
  affinity(p);
  R_ = Eigen::MatrixXd::Identity(N_.rows(), N_.cols()) - N_;
  return R_;
}

// With R = L - L_des, df = 2 sum_ij R_ij dL_ij = -2 sum_ij R_ij dN_ij. From N_ij = s_i s_j A_ij and
// ds_i = -s_i dd_i / (2 d_i):  dN_ij = s_i s_j dA_ij - N_ij (dd_i / d_i + dd_j / d_j) / 2.
// L is symmetric, so replacing R by its symmetric part changes f by a constant only; with R symmetric
// and dd_i = sum_j dA_ij the two degree terms are equal and
//   df = sum_ij W_ij dA_ij,   W_ij = 2 u_i - 2 R_ij s_i s_j,   u_i = sum_j R_ij N_ij / d_i.
// dA_ij = 2 (p_i - p_j) . (dp_i - dp_j) collects W_kj + W_jk on the pair (k, j):
//   df/dp_k = 4 sum_j C_kj (p_k - p_j),   C_ij = u_i + u_j - 2 R_ij s_i s_j,
// i.e. the rows of 4 (diag(C 1) - C) P, P the n x 3 matrix of the points (C's diagonal cancels).
double LaplacianWorkspace::error(const std::vector<Eigen::Vector3d>& p, const Eigen::MatrixXd& desired,
                                 Eigen::MatrixX3d* grad) {
  affinity(p);
  const Eigen::Index n = d_.size();
  R_ = Eigen::MatrixXd::Identity(n, n) - N_ - desired;
  if (!grad) return R_.squaredNorm();
  Rs_ = 0.5 * (R_ + R_.transpose());
  u_ = Rs_.cwiseProduct(N_).rowwise().sum().cwiseQuotient(d_);
  C_ = -2.0 * Rs_.cwiseProduct(ss_);
  C_.colwise() += u_;
  C_.rowwise() += u_.transpose();
  P_.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) P_.row(i) = p[i].transpose();
  CP_.noalias() = C_ * P_;
  *grad = 4.0 * (C_.rowwise().sum().asDiagonal() * P_ - CP_);
  return R_.squaredNorm();
}

Eigen::MatrixXd normalized_laplacian(const std::vector<Eigen::Vector3d>& p) {
  return LaplacianWorkspace().laplacian(p);
}

double laplacian_error(const std::vector<Eigen::Vector3d>& p, int self, const Eigen::MatrixXd& desired,
                       Eigen::Vector3d* grad_self) {
  check_desired(desired, static_cast<Eigen::Index>(p.size()), self);
  LaplacianWorkspace workspace;
  if (!grad_self) return workspace.error(p, desired, nullptr);
  Eigen::MatrixX3d grad;
  const double f = workspace.error(p, desired, &grad);
  *grad_self = grad.row(self).transpose();
  return f;
}

traj::PenaltyTerm laplacian_formation_term(std::vector<traj::Trajectory> others, const Eigen::MatrixXd& desired,
                                           int self, std::int64_t t0_ns, double weight) {
  check_desired(desired, static_cast<Eigen::Index>(others.size()) + 1, self);
  if (!(weight > 0.0) || !std::isfinite(weight))
    throw std::invalid_argument("laplacian_formation_term: weight must be positive and finite");
  struct Other {
    traj::Trajectory traj;
    double offset;  // the plan start t0_ns on this trajectory's clock, s
    int index;      // its row in desired
  };
  std::vector<Other> agents;
  for (traj::Trajectory& traj : others) {
    if (traj.empty() || traj.dim() != 3)
      throw std::invalid_argument("laplacian_formation_term: expected non-empty 3-D trajectories");
    const double offset = traj.local_time(t0_ns);
    const int k = static_cast<int>(agents.size());
    agents.push_back({std::move(traj), offset, k < self ? k : k + 1});
  }
  // What one sample needs besides the workspace, sized once: the points and their velocities.
  const Eigen::Index n = static_cast<Eigen::Index>(agents.size()) + 1;
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(n));
  Eigen::MatrixX3d v = Eigen::MatrixX3d::Zero(n, 3), grad(n, 3);  // dp_i/dt, 0 for self
  return [agents = std::move(agents), desired, self, weight, workspace = LaplacianWorkspace(), p = std::move(p),
          v = std::move(v), grad = std::move(grad)](const traj::Sample& s, traj::SampleGrad& g) mutable {
    p[self] = s.p;
    for (const Other& other : agents) {
      const Motion m = motion(other.traj, other.offset + s.t);
      p[other.index] = m.p;
      v.row(other.index) = m.v.transpose();
    }
    const double f = workspace.error(p, desired, &grad);
    g.p += weight * grad.row(self).transpose();
    g.t += weight * grad.cwiseProduct(v).sum();
    return weight * f;
  };
}

}  // namespace dg::planner
