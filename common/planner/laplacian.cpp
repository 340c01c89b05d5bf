#include "planner/laplacian.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "planner/terms.hpp"

namespace dg::planner {

namespace {

// N = D^{-1/2} A D^{-1/2}, so L = I - N, with s_i = d_i^{-1/2} and the degrees d_i.
struct Affinity {
  Eigen::MatrixXd N;
  Eigen::VectorXd s, d;
};

Affinity affinity(const std::vector<Eigen::Vector3d>& p) {
  const Eigen::Index n = static_cast<Eigen::Index>(p.size());
  if (n < 2) throw std::invalid_argument("normalized_laplacian: needs at least 2 points");
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) A(i, j) = A(j, i) = (p[i] - p[j]).squaredNorm();
  const Eigen::VectorXd d = A.rowwise().sum();
  // A non-finite point makes d non-finite; d_i = 0 only if p_i coincides with every other point.
  if (!d.allFinite() || !(d.array() > 0.0).all())
    throw std::invalid_argument("normalized_laplacian: points must be finite and not all coincident");
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  // s_i s_j rather than D^{-1/2} A D^{-1/2} as products: N comes out exactly symmetric.
  return {A.cwiseProduct(s * s.transpose()), s, d};
}

void check_desired(const Eigen::MatrixXd& desired, Eigen::Index n, int self) {
  if (desired.rows() != n || desired.cols() != n || !desired.allFinite())
    throw std::invalid_argument("laplacian: desired must be a finite n x n matrix, n = number of agents");
  if (self < 0 || self >= n) throw std::invalid_argument("laplacian: self out of range");
}

// f and its gradient with respect to every point, row i = df/dp_i (n x 3).
//
// With R = L - L_des, df = 2 sum_ij R_ij dL_ij = -2 sum_ij R_ij dN_ij. From N_ij = s_i s_j A_ij and
// ds_i = -s_i dd_i / (2 d_i):  dN_ij = s_i s_j dA_ij - N_ij (dd_i / d_i + dd_j / d_j) / 2.
// L is symmetric, so replacing R by its symmetric part changes f by a constant only; with R symmetric
// and dd_i = sum_j dA_ij the two degree terms are equal and
//   df = sum_ij W_ij dA_ij,   W_ij = 2 u_i - 2 R_ij s_i s_j,   u_i = sum_j R_ij N_ij / d_i.
// dA_ij = 2 (p_i - p_j) . (dp_i - dp_j) collects W_kj + W_jk on the pair (k, j):
//   df/dp_k = 4 sum_j C_kj (p_k - p_j),   C_ij = u_i + u_j - 2 R_ij s_i s_j,
// i.e. the rows of 4 (diag(C 1) - C) P, P the n x 3 matrix of the points (C's diagonal cancels).
double error_and_gradient(const std::vector<Eigen::Vector3d>& p, const Eigen::MatrixXd& desired,
                          Eigen::MatrixX3d& grad) {
  const Affinity a = affinity(p);
  const Eigen::Index n = a.d.size();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n) - a.N - desired;
  const Eigen::MatrixXd Rs = 0.5 * (R + R.transpose());
  const Eigen::VectorXd u = Rs.cwiseProduct(a.N).rowwise().sum().cwiseQuotient(a.d);
  Eigen::MatrixXd C = -2.0 * Rs.cwiseProduct(a.s * a.s.transpose());
  C.colwise() += u;
  C.rowwise() += u.transpose();
  Eigen::MatrixX3d P(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) P.row(i) = p[i].transpose();
  grad = 4.0 * (C.rowwise().sum().asDiagonal() * P - C * P);
  return R.squaredNorm();
}

}  // namespace

Eigen::MatrixXd normalized_laplacian(const std::vector<Eigen::Vector3d>& p) {
  const Affinity a = affinity(p);
  return Eigen::MatrixXd::Identity(a.N.rows(), a.N.cols()) - a.N;
}

double laplacian_error(const std::vector<Eigen::Vector3d>& p, int self, const Eigen::MatrixXd& desired,
                       Eigen::Vector3d* grad_self) {
  check_desired(desired, static_cast<Eigen::Index>(p.size()), self);
  if (!grad_self) return (normalized_laplacian(p) - desired).squaredNorm();
  Eigen::MatrixX3d grad;
  const double f = error_and_gradient(p, desired, grad);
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
  return [agents = std::move(agents), desired, self, weight](const traj::Sample& s, traj::SampleGrad& g) {
    const std::size_t n = agents.size() + 1;
    std::vector<Eigen::Vector3d> p(n);
    Eigen::MatrixX3d v = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(n), 3);  // dp_i/dt, 0 for self
    p[self] = s.p;
    for (const Other& other : agents) {
      const Motion m = motion(other.traj, other.offset + s.t);
      p[other.index] = m.p;
      v.row(other.index) = m.v.transpose();
    }
    Eigen::MatrixX3d grad;
    const double f = error_and_gradient(p, desired, grad);
    g.p += weight * grad.row(self).transpose();
    g.t += weight * grad.cwiseProduct(v).sum();
    return weight * f;
  };
}

}  // namespace dg::planner
