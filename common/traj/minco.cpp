#include "traj/minco.hpp"

#include <cmath>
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
  coeffs_.setZero(n, head.rows());
  T_.setZero(pieces);
  solved_ = false;
  if constexpr (kReduced) {
    for (States* s : {&p_, &v_, &a_, &lambda_v_, &lambda_a_}) s->setZero(Dim, pieces + 1);
    inv_T_.resize(pieces);
    upper_.resize(pieces);
    lower_.resize(pieces);
    inv_pivot_.resize(pieces);
  } else {
    system_.reset(n);
    adjoint_.setZero(n, head.rows());
  }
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
  if constexpr (kReduced)
    solve_reduced(q);
  else
    solve_banded(q);
  solved_ = true;
}

template <int Dim>
void MincoN<Dim>::solve_banded(const Eigen::Ref<const Eigen::MatrixXd>& q) {
  const int M = pieces_;
  const Eigen::VectorXd& T = T_;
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
    e += 36.0 * c3.squaredNorm() * t1 + 144.0 * c3.dot(c4) * t2 + 192.0 * c4.squaredNorm() * t3 +
         240.0 * c3.dot(c5) * t3 + 720.0 * c4.dot(c5) * t4 + 720.0 * c5.squaredNorm() * t5;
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
    gT(i) += jerk.squaredNorm();
  }
}

template <int Dim>
void MincoN<Dim>::propagate_grad(const Coeffs& gc, const Eigen::VectorXd& gT, Waypoints& gq,
                                 Eigen::VectorXd& gT_total) {
  require_solved();
  if (gc.rows() != coeffs_.rows() || gc.cols() != dim() || gT.size() != pieces_)
    throw std::invalid_argument("Minco::propagate_grad: gc must be 6M x D and gT of size M");
  gq.resize(dim(), pieces_ - 1);
  gT_total = gT;
  if constexpr (kReduced)
    propagate_reduced(gc, gq, gT_total);
  else
    propagate_banded(gc, gq, gT_total);
}

template <int Dim>
void MincoN<Dim>::propagate_banded(const Coeffs& gc, Waypoints& gq, Eigen::VectorXd& gT_total) {
  const int M = pieces_;
  // c = A^-1 b  =>  dK/db = A^-T gc (the adjoint), and dK/dT_i = gT_i - adjoint . (dA/dT_i) c, where
  // row r of (dA/dT_i) c is the next derivative of the quantity that row evaluates at T_i.
  adjoint_ = gc;
  system_.solve_transposed(adjoint_);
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

// The reduced form. Piece i runs from waypoint i to i+1 over T = T_i; with d = p_{i+1} - p_i, its
// Hermite coefficients are c0 = p_i, c1 = v_i, c2 = a_i / 2 and
//   c3 = 10 d/T^3 - (6 v_i + 4 v_{i+1})/T^2 - (3 a_i - a_{i+1})/(2T)
//   c4 = -15 d/T^4 + (8 v_i + 7 v_{i+1})/T^3 + (3 a_i - 2 a_{i+1})/(2T^2)
//   c5 = 6 d/T^5 - 3 (v_i + v_{i+1})/T^4 - (a_i - a_{i+1})/(2T^3),
// so its jerk and snap at either end are linear in its end states:
//   jerk(0) = 60 d/T^3 - (36 v_i + 24 v_{i+1})/T^2 - (9 a_i - 3 a_{i+1})/T
//   jerk(T) = 60 d/T^3 - (24 v_i + 36 v_{i+1})/T^2 - (3 a_i - 9 a_{i+1})/T
//   snap(0) = -360 d/T^4 + (192 v_i + 168 v_{i+1})/T^3 + (36 a_i - 24 a_{i+1})/T^2
//   snap(T) = 360 d/T^4 - (168 v_i + 192 v_{i+1})/T^3 - (24 a_i - 36 a_{i+1})/T^2.
// Waypoint j's two rows of F(v, a; p, T) = 0 are snap_j(0) - snap_{j-1}(T_{j-1}) (its v row) and
// jerk_{j-1}(T_{j-1}) - jerk_j(0) (its a row): half of dE/dv_j and dE/da_j, hence H = dF/d(v, a) is
// symmetric, with the blocks below.
namespace {

// (x, y) columns dst -= m (x, y) columns src: a 2 x 2 block times a 2 x D block whose rows are x, y.
template <class States>
EIGEN_ALWAYS_INLINE void subtract_block(const Eigen::Matrix2d& m, States& x, States& y, int dst, int src) {
  x.col(dst) -= m(0, 0) * x.col(src) + m(0, 1) * y.col(src);
  y.col(dst) -= m(1, 0) * x.col(src) + m(1, 1) * y.col(src);
}

// (x, y) column j <- m (x, y) column j.
template <class States>
EIGEN_ALWAYS_INLINE void multiply_block(const Eigen::Matrix2d& m, States& x, States& y, int j) {
  const Eigen::Matrix<double, States::RowsAtCompileTime, 1> xj = x.col(j);
  x.col(j) = m(0, 0) * xj + m(0, 1) * y.col(j);
  y.col(j) = m(1, 0) * xj + m(1, 1) * y.col(j);
}

}  // namespace

template <int Dim>
void MincoN<Dim>::solve_reduced(const Eigen::Ref<const Eigen::MatrixXd>& q) {
  const int M = pieces_;
  p_.col(0) = head_.col(0);
  v_.col(0) = head_.col(1);
  a_.col(0) = head_.col(2);
  p_.middleCols(1, M - 1) = q;
  p_.col(M) = tail_.col(0);
  v_.col(M) = tail_.col(1);
  a_.col(M) = tail_.col(2);
  for (int i = 0; i < M; ++i) {
    const double i1 = 1.0 / T_(i), i2 = i1 * i1, i3 = i2 * i1, i4 = i3 * i1, i5 = i4 * i1;
    inv_T_[i] = {i1, i2, i3, i4, i5, i5 * i1};
    upper_[i] << 168.0 * i3, -24.0 * i2, 24.0 * i2, -3.0 * i1;  // d(waypoint i's rows) / d(v, a)_{i+1}
  }
  for (int j = 1; j < M; ++j) {
    const auto [a1, a2, a3, a4, a5, a6] = inv_T_[j - 1];
    const auto [b1, b2, b3, b4, b5, b6] = inv_T_[j];
    const auto d0 = p_.col(j) - p_.col(j - 1), d1 = p_.col(j + 1) - p_.col(j);
    v_.col(j) = 360.0 * (a4 * d0 + b4 * d1);  // the right-hand side, -F at (v, a) = 0
    a_.col(j) = 60.0 * (b3 * d1 - a3 * d0);
    Eigen::Matrix2d pivot;
    pivot << 192.0 * (a3 + b3), 36.0 * (b2 - a2), 36.0 * (b2 - a2), 9.0 * (a1 + b1);
    if (j > 1) {
      lower_[j] = upper_[j - 1].transpose() * inv_pivot_[j - 1];
      pivot -= lower_[j] * upper_[j - 1];
    }
    const double det = pivot(0, 0) * pivot(1, 1) - pivot(0, 1) * pivot(1, 0);
    if (!(det > 0.0) || !std::isfinite(det) || !(pivot(0, 0) > 0.0))
      throw std::runtime_error("Minco: durations so extreme that the system is numerically singular");
    inv_pivot_[j] = Eigen::Matrix2d{{pivot(1, 1), -pivot(0, 1)}, {-pivot(1, 0), pivot(0, 0)}} / det;
  }
  if (M > 1) {  // the boundary states are known: their terms move to the right-hand side
    subtract_block(upper_[0].transpose(), v_, a_, 1, 0);
    subtract_block(upper_[M - 1], v_, a_, M - 1, M);
    solve_blocks(v_, a_);
  }
  for (int i = 0; i < M; ++i) {
    const auto [i1, i2, i3, i4, i5, i6] = inv_T_[i];
    const auto d = p_.col(i + 1) - p_.col(i), v0 = v_.col(i), v1 = v_.col(i + 1), a0 = a_.col(i), a1 = a_.col(i + 1);
    coeffs_.row(6 * i) = p_.col(i).transpose();
    coeffs_.row(6 * i + 1) = v0.transpose();
    coeffs_.row(6 * i + 2) = 0.5 * a0.transpose();
    coeffs_.row(6 * i + 3) = (10.0 * i3 * d - i2 * (6.0 * v0 + 4.0 * v1) - 0.5 * i1 * (3.0 * a0 - a1)).transpose();
    coeffs_.row(6 * i + 4) =
        (-15.0 * i4 * d + i3 * (8.0 * v0 + 7.0 * v1) + 0.5 * i2 * (3.0 * a0 - 2.0 * a1)).transpose();
    coeffs_.row(6 * i + 5) = (6.0 * i5 * d - 3.0 * i4 * (v0 + v1) - 0.5 * i3 * (a0 - a1)).transpose();
  }
}

template <int Dim>
void MincoN<Dim>::solve_blocks(States& x, States& y) const {
  const int n = pieces_ - 1;  // interior waypoints 1..n
  for (int j = 2; j <= n; ++j) subtract_block(lower_[j], x, y, j, j - 1);
  multiply_block(inv_pivot_[n], x, y, n);
  for (int j = n - 1; j >= 1; --j) {
    subtract_block(upper_[j], x, y, j, j + 1);
    multiply_block(inv_pivot_[j], x, y, j);
  }
}

// K depends on (q, T) through the Hermite coefficients, and through (v, a), which solve
// F(v, a; q, T) = 0. With lambda = H^-1 dK/d(v, a) (H is symmetric), the total derivative in any
// parameter theta is dK/dtheta = dK/dc . dc/dtheta - lambda . dF/dtheta. F is itself made of the
// pieces' jerk and snap at their ends, functions of (c3, c4, c5) and T: lambda . F = sum_i h_i . c_i
// + (its explicit dependence on T_i), so both terms go through one dc/dtheta with gc - h.
template <int Dim>
void MincoN<Dim>::propagate_reduced(const Coeffs& gc, Waypoints& gq, Eigen::VectorXd& gT_total) {
  using Vec = Eigen::Matrix<double, Dim, 1>;
  const int M = pieces_;
  // dK/d(v, a) at every waypoint: piece i adds its start's terms and sets its end's, the first of
  // that column. The boundary columns are fixed states and are zeroed before the solve.
  lambda_v_.col(0).setZero();
  lambda_a_.col(0).setZero();
  for (int i = 0; i < M; ++i) {
    const auto [i1, i2, i3, i4, i5, i6] = inv_T_[i];
    const Vec g3 = gc.row(6 * i + 3).transpose(), g4 = gc.row(6 * i + 4).transpose(),
              g5 = gc.row(6 * i + 5).transpose();
    lambda_v_.col(i) += gc.row(6 * i + 1).transpose() - 6.0 * i2 * g3 + 8.0 * i3 * g4 - 3.0 * i4 * g5;
    lambda_a_.col(i) += 0.5 * gc.row(6 * i + 2).transpose() - 1.5 * i1 * g3 + 1.5 * i2 * g4 - 0.5 * i3 * g5;
    lambda_v_.col(i + 1) = -4.0 * i2 * g3 + 7.0 * i3 * g4 - 3.0 * i4 * g5;
    lambda_a_.col(i + 1) = 0.5 * i1 * g3 - i2 * g4 + 0.5 * i3 * g5;
  }
  lambda_v_.col(0).setZero();
  lambda_a_.col(0).setZero();
  lambda_v_.col(M).setZero();
  lambda_a_.col(M).setZero();
  if (M > 1) solve_blocks(lambda_v_, lambda_a_);
  for (int i = 0; i < M; ++i) {
    const double t = T_(i);
    const auto [i1, i2, i3, i4, i5, i6] = inv_T_[i];
    const auto lv0 = lambda_v_.col(i), la0 = lambda_a_.col(i), lv1 = lambda_v_.col(i + 1), la1 = lambda_a_.col(i + 1);
    // piece i's part of lambda . F = lv0 . snap(0) - la0 . jerk(0) - lv1 . snap(T) + la1 . jerk(T)
    const Vec g3 = gc.row(6 * i + 3).transpose() - 6.0 * (la1 - la0);
    const Vec g4 = gc.row(6 * i + 4).transpose() - 24.0 * (lv0 - lv1 + t * la1);
    const Vec g5 = gc.row(6 * i + 5).transpose() - 60.0 * t * (t * la1 - 2.0 * lv1);
    const Vec gd = 10.0 * i3 * g3 - 15.0 * i4 * g4 + 6.0 * i5 * g5;  // d/d(p_{i+1} - p_i)
    if (i > 0) gq.col(i - 1) += gc.row(6 * i).transpose() - gd;
    if (i + 1 < M) gq.col(i) = gd;
    const Vec d = p_.col(i + 1) - p_.col(i);
    const auto v0 = v_.col(i), v1 = v_.col(i + 1), a0 = a_.col(i), a1 = a_.col(i + 1);
    const auto c4 = coeffs_.row(6 * i + 4).transpose(), c5 = coeffs_.row(6 * i + 5).transpose();
    gT_total(i) += g3.dot(-30.0 * i4 * d + i3 * (12.0 * v0 + 8.0 * v1) + 0.5 * i2 * (3.0 * a0 - a1)) +
                   g4.dot(60.0 * i5 * d - i4 * (24.0 * v0 + 21.0 * v1) - i3 * (3.0 * a0 - 2.0 * a1)) +
                   g5.dot(-30.0 * i6 * d + 12.0 * i5 * (v0 + v1) + 1.5 * i4 * (a0 - a1)) -
                   la1.dot(24.0 * c4 + 120.0 * t * c5) + 120.0 * lv1.dot(c5);
  }
}

template class MincoN<Eigen::Dynamic>;
template class MincoN<3>;
template class MincoN<5>;

}  // namespace dg::traj
