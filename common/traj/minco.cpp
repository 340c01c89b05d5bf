#include "traj/minco.hpp"

#include <stdexcept>
#include <string>

namespace dg::traj {

namespace {

// The six rows joining piece i to piece i+1 (rows 6i+3 .. 6i+8) evaluate sigma_i^(kOrder[r]) at T_i;
// all but the waypoint row subtract the same derivative of piece i+1 at local time 0, which is
// kOrder[r]! * c_{i+1, kOrder[r]}. Putting the jerk and snap rows first keeps the band at (6, 6)
// and the leading pivots nonzero, so no pivoting is needed.
constexpr int kOrder[6] = {3, 4, 0, 0, 1, 2};
constexpr int kWaypointRow = 2;  // row 6i+3+2 = 6i+5: sigma_i(T_i) = q_i
constexpr double kFactorial[6] = {1, 1, 2, 6, 24, 120};

// a . b summed in the order d = 0, 1, ...: Eigen sums a fixed-size row in another order than a
// run-time sized one, and every MincoN is to agree with Minco to the last bit (which keeps the
// missions of the planners that switched to a fixed size exactly as they were).
template <class A, class B>
double dot_in_order(const A& a, const B& b) {
  double sum = a(0) * b(0);
  for (Eigen::Index d = 1; d < a.size(); ++d) sum += a(d) * b(d);
  return sum;
}

}  // namespace

template <int Dim>
void MincoN<Dim>::set_conditions(const Eigen::Ref<const Eigen::MatrixXd>& head,
                                 const Eigen::Ref<const Eigen::MatrixXd>& tail, int pieces) {
  if (pieces < 1) throw std::invalid_argument("Minco: need at least one piece, got " + std::to_string(pieces));
  if (head.cols() != 3 || tail.cols() != 3 || head.rows() != tail.rows() || head.rows() < 1 ||
      (Dim != Eigen::Dynamic && head.rows() != Dim))
    throw std::invalid_argument("Minco: head and tail must both be D x 3 (p, v, a), got " +
                                std::to_string(head.rows()) + "x" + std::to_string(head.cols()) + " and " +
                                std::to_string(tail.rows()) + "x" + std::to_string(tail.cols()));
  if (!head.allFinite() || !tail.allFinite()) throw std::invalid_argument("Minco: boundary states must be finite");
  head_ = head;
  tail_ = tail;
  pieces_ = pieces;
  const int n = kCoeffs * pieces;
  system_.reset(n);
  coeffs_.setZero(n, head.rows());
  adjoint_.setZero(n, head.rows());
  T_.setZero(pieces);
  solved_ = false;
}

template <int Dim>
void MincoN<Dim>::set_parameters(const Eigen::Ref<const Eigen::MatrixXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& T) {
  const int M = pieces_, D = dim();
  if (M == 0) throw std::logic_error("Minco: set_conditions() before set_parameters()");
  if (q.rows() != D || q.cols() != M - 1 || T.size() != M)
    throw std::invalid_argument("Minco: expected q " + std::to_string(D) + "x" + std::to_string(M - 1) + " and " +
                                std::to_string(M) + " durations, got q " + std::to_string(q.rows()) + "x" +
                                std::to_string(q.cols()) + " and " + std::to_string(T.size()));
  if (!(T.array() > 0.0).all() || !T.allFinite())
    throw std::invalid_argument("Minco: piece durations must be positive and finite");
  if (!q.allFinite()) throw std::invalid_argument("Minco: waypoints must be finite");

  solved_ = false;
  T_ = T;
  system_.reset(kCoeffs * M);
  auto& A = system_;
  for (int k = 0; k < 3; ++k) A(k, k) = kFactorial[k];
  for (int i = 0; i + 1 < M; ++i) {
    const auto beta = basis_all(T(i));
    for (int r = 0; r < 6; ++r) {
      const int row = 6 * i + 3 + r, order = kOrder[r];
      for (int k = 0; k < kCoeffs; ++k)  // (from k = order on, the compiler makes a memcpy call of it)
        if (k >= order) A(row, 6 * i + k) = beta(k, order);
      if (r != kWaypointRow) A(row, 6 * (i + 1) + order) = -kFactorial[order];
    }
  }
  const auto beta = basis_all(T(M - 1));
  for (int k = 0; k < 3; ++k)
    for (int j = k; j < kCoeffs; ++j) A(6 * M - 3 + k, 6 * (M - 1) + j) = beta(j, k);
  A.factorize();

  coeffs_.setZero();
  coeffs_.template topRows<3>() = head_.transpose();
  for (int i = 0; i + 1 < M; ++i) coeffs_.row(6 * i + 3 + kWaypointRow) = q.col(i).transpose();
  coeffs_.template bottomRows<3>() = tail_.transpose();
  A.solve(coeffs_);
  solved_ = true;
}

template <int Dim>
void MincoN<Dim>::require_solved() const {
  if (!solved_) throw std::logic_error("Minco: no solution; call set_parameters() first");
}

template <int Dim>
double MincoN<Dim>::energy() const {
  require_solved();
  double e = 0.0;
  for (int i = 0; i < pieces_; ++i) {
    const double t1 = T_(i), t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const auto c3 = coeffs_.row(6 * i + 3), c4 = coeffs_.row(6 * i + 4), c5 = coeffs_.row(6 * i + 5);
    e += 36.0 * dot_in_order(c3, c3) * t1 + 144.0 * dot_in_order(c3, c4) * t2 + 192.0 * dot_in_order(c4, c4) * t3 +
         240.0 * dot_in_order(c3, c5) * t3 + 720.0 * dot_in_order(c4, c5) * t4 + 720.0 * dot_in_order(c5, c5) * t5;
  }
  return e;
}

template <int Dim>
void MincoN<Dim>::add_energy_grad(Coeffs& gc, Eigen::VectorXd& gT) const {
  require_solved();
  if (gc.rows() != coeffs_.rows() || gc.cols() != coeffs_.cols() || gT.size() != pieces_)
    throw std::invalid_argument("Minco::add_energy_grad: gc must be 6M x D and gT of size M");
  for (int i = 0; i < pieces_; ++i) {
    const double t1 = T_(i), t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const auto c3 = coeffs_.row(6 * i + 3), c4 = coeffs_.row(6 * i + 4), c5 = coeffs_.row(6 * i + 5);
    gc.row(6 * i + 3) += 72.0 * t1 * c3 + 144.0 * t2 * c4 + 240.0 * t3 * c5;
    gc.row(6 * i + 4) += 144.0 * t2 * c3 + 384.0 * t3 * c4 + 720.0 * t4 * c5;
    gc.row(6 * i + 5) += 240.0 * t3 * c3 + 720.0 * t4 * c4 + 1440.0 * t5 * c5;
    // dE/dT_i at fixed c is the integrand at the end of the piece: the squared jerk there.
    const auto jerk = 6.0 * c3 + 24.0 * t1 * c4 + 60.0 * t2 * c5;
    gT(i) += dot_in_order(jerk, jerk);
  }
}

template <int Dim>
void MincoN<Dim>::propagate_grad(const Coeffs& gc, const Eigen::VectorXd& gT, Waypoints& gq,
                                 Eigen::VectorXd& gT_total) {
  require_solved();
  const int M = pieces_, D = dim();
  if (gc.rows() != coeffs_.rows() || gc.cols() != D || gT.size() != M)
    throw std::invalid_argument("Minco::propagate_grad: gc must be 6M x D and gT of size M");
  // c = A^-1 b  =>  dK/db = A^-T gc (the adjoint), and dK/dT_i = gT_i - adjoint . (dA/dT_i) c, where
  // row r of (dA/dT_i) c is the next derivative of the quantity that row evaluates at T_i.
  adjoint_ = gc;
  system_.solve_transposed(adjoint_);
  gq.resize(D, M - 1);
  gT_total = gT;
  for (int i = 0; i < M; ++i) {
    const auto c = coeffs_.template middleRows<kCoeffs>(6 * i);
    const auto beta = basis_all(T_(i));
    const bool last = i + 1 == M;
    const int first_row = last ? 6 * M - 3 : 6 * i + 3, rows = last ? 3 : 6;
    for (int r = 0; r < rows; ++r) {
      const int order = last ? r : kOrder[r];
      const Eigen::Matrix<double, kCoeffs, 1> c_adj = c * adjoint_.row(first_row + r).transpose();
      gT_total(i) -= beta.col(order + 1).dot(c_adj);
    }
    if (!last) gq.col(i) = adjoint_.row(6 * i + 3 + kWaypointRow).transpose();
  }
}

template class MincoN<Eigen::Dynamic>;
template class MincoN<3>;
template class MincoN<5>;

}  // namespace dg::traj
