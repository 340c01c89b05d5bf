#include "guidance/optimizer.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "traj/penalty.hpp"

namespace dg::guidance {

namespace {

using traj::cubic_penalty;
using traj::Penalty1D;

// Two-sided bound penalty of x in [lo, hi]; adds its slope to *grad.
double bound_penalty(double x, double lo, double hi, double w, double* grad) {
  const Penalty1D below = cubic_penalty(lo - x), above = cubic_penalty(x - hi);
  *grad += w * (above.slope - below.slope);
  return w * (below.value + above.value);
}

}  // namespace

struct DvsObjective::Context {
  Vector5d scale;
  DvsLimits limits;
  OptimizerParams params;
  const formation::Formation* formation;
  const Environment* env;
  std::vector<std::pair<int, int>> pairs;
  std::vector<Eigen::Vector2d> contour;  // hull_corners: the slots that can be fastest

  // Penalty density at one sample of the scaled trajectory and its partials (paper eq. 11-13 and
  // design.md §4.4).
  double density(const traj::Sample& s, traj::SampleGrad& g) const;
};

double DvsObjective::Context::density(const traj::Sample& s, traj::SampleGrad& g) const {
  const Vector5d sigma = s.p.cwiseQuotient(scale), vel = s.v.cwiseQuotient(scale), acc = s.a.cwiseQuotient(scale);
  Vector5d g_sigma = Vector5d::Zero(), g_vel = Vector5d::Zero(), g_acc = Vector5d::Zero();
  const Dvs dvs = Dvs::from_vector(sigma), rate = Dvs::from_vector(vel), accel = Dvs::from_vector(acc);
  const double r = dvs.r, alpha = dvs.alpha;
  if (!(r > 0.0) || !(alpha > 0.0)) return std::numeric_limits<double>::quiet_NaN();  // line search backs off
  const Gain gx = gain_x(r, alpha), gy = gain_y(r, alpha);
  double cost = 0.0;

  // Contour points (the hull's corners) p_j = p_W + (g_x c_x, g_y c_y, z): velocity v_W + (g_x' c_x, g_y' c_y, 0),
  // likewise acceleration. The partials w.r.t. the gains' rates are summed first and chained once.
  const GainRates rx = gain_rates(gx, rate.r, rate.alpha, accel.r, accel.alpha);
  const GainRates ry = gain_rates(gy, rate.r, rate.alpha, accel.r, accel.alpha);
  const double v2 = limits.v_max * limits.v_max, a2 = limits.a_max * limits.a_max, wd = params.w_dynamics;
  double gx1 = 0.0, gy1 = 0.0, gx2 = 0.0, gy2 = 0.0;
  for (const Eigen::Vector2d& c : contour) {
    const Eigen::Vector3d v = rate.p_W + Eigen::Vector3d(rx.d1 * c.x(), ry.d1 * c.y(), 0.0);
    const Eigen::Vector3d a = accel.p_W + Eigen::Vector3d(rx.d2 * c.x(), ry.d2 * c.y(), 0.0);
    const Penalty1D pv = cubic_penalty(v.squaredNorm() - v2), pa = cubic_penalty(a.squaredNorm() - a2);
    cost += wd * (pv.value + pa.value);
    const Eigen::Vector3d dv = 2.0 * wd * pv.slope * v, da = 2.0 * wd * pa.slope * a;
    g_vel.head<3>() += dv;
    g_acc.head<3>() += da;
    gx1 += dv.x() * c.x();
    gy1 += dv.y() * c.y();
    gx2 += da.x() * c.x();
    gy2 += da.y() * c.y();
  }
  const Eigen::Matrix<double, 6, 1> shape_grad = gx1 * rx.j1 + gy1 * ry.j1 + gx2 * rx.j2 + gy2 * ry.j2;
  g_sigma(kR) += shape_grad(0);
  g_sigma(kAlpha) += shape_grad(1);
  g_vel(kR) += shape_grad(2);
  g_vel(kAlpha) += shape_grad(3);
  g_acc(kR) += shape_grad(4);
  g_acc(kAlpha) += shape_grad(5);

  cost += bound_penalty(r, limits.r_min, limits.r_max, params.w_bounds, &g_sigma(kR));
  cost += bound_penalty(alpha, limits.alpha_min, limits.alpha_max, params.w_bounds, &g_sigma(kAlpha));
  if (limits.shape) {
    const double r_star = limits.shape->x(), dr = r / r_star - 1.0, da = alpha - limits.shape->y();
    cost += params.w_shape * (dr * dr + da * da);
    g_sigma(kR) += 2.0 * params.w_shape * dr / r_star;
    g_sigma(kAlpha) += 2.0 * params.w_shape * da;
  }

  // Slots: p_i = p_W + (a o_x, b o_y, o_z) with a = g_x / r0, b = g_y / r0, Dvs::slot with the gains
  // taken from the tables of their partials (dvs.hpp says why).
  const double r0 = formation->r0, ga = gx.value / r0, gb = gy.value / r0;
  double d_ga = 0.0, d_gb = 0.0;  // dP/da, dP/db
  const double ls2 = limits.l_s * limits.l_s;
  for (const auto& [i, j] : pairs) {
    const Eigen::Vector3d o = formation->slots[i].offset - formation->slots[j].offset;
    const double ox2 = o.x() * o.x(), oy2 = o.y() * o.y();
    const Penalty1D p = cubic_penalty(ls2 - (ga * ga * ox2 + gb * gb * oy2 + o.z() * o.z()));
    cost += params.w_spacing * p.value;
    d_ga -= 2.0 * params.w_spacing * p.slope * ga * ox2;
    d_gb -= 2.0 * params.w_spacing * p.slope * gb * oy2;
  }
  if (env) {
    for (const formation::Slot& slot : formation->slots) {
      const Eigen::Vector3d& o = slot.offset;
      const Eigen::Vector3d p = dvs.p_W + Eigen::Vector3d(ga * o.x(), gb * o.y(), o.z());
      if (env->distance(p) >= limits.clearance) continue;
      Eigen::Vector3d grad;
      const Penalty1D pc = cubic_penalty(limits.clearance - env->distance(p, &grad));
      cost += params.w_clearance * pc.value;
      const Eigen::Vector3d dp = -params.w_clearance * pc.slope * grad;
      g_sigma.head<3>() += dp;
      d_ga += dp.x() * o.x();
      d_gb += dp.y() * o.y();
    }
  }
  g_sigma(kR) += (d_ga * gx.dr + d_gb * gy.dr) / r0;
  g_sigma(kAlpha) += (d_ga * gx.da + d_gb * gy.da) / r0;

  g.p += g_sigma.cwiseQuotient(scale);
  g.v += g_vel.cwiseQuotient(scale);
  g.a += g_acc.cwiseQuotient(scale);
  return cost;
}

DvsObjective::DvsObjective(const DvsHead& head, const DvsHead& tail, int pieces, const DvsLimits& limits,
                           const formation::Formation& formation, const Environment* env, const OptimizerParams& params)
    : scale_(params.w_energy.cwiseSqrt()),
      context_([&] {
        if (!(params.w_energy.array() > 0.0).all())
          throw std::invalid_argument("DvsObjective: jerk weights must be > 0");
        if (!(limits.v_max > 0.0) || !(limits.a_max > 0.0))
          throw std::invalid_argument("DvsObjective: v_max, a_max must be > 0");
        if (!(formation.r0 > 0.0)) throw std::invalid_argument("DvsObjective: formation r0 must be > 0");
        return std::make_shared<const Context>(
            Context{scale_, limits, params, &formation, env,
                    limits.l_s > 0.0 ? neighbour_pairs(formation) : std::vector<std::pair<int, int>>{},
                    hull_corners(formation)});
      }()),
      minco_(scale_.asDiagonal() * head, scale_.asDiagonal() * tail, pieces, params.w_time,
             traj::SampledPenalty(
                 params.samples_per_piece,
                 {[c = context_](const traj::Sample& s, traj::SampleGrad& g) { return c->density(s, g); }})) {}

Eigen::VectorXd DvsObjective::pack(const Eigen::MatrixXd& q, const Eigen::VectorXd& T) const {
  return minco_.pack(scale_.asDiagonal() * q, T);
}

traj::Trajectory DvsObjective::trajectory(const Eigen::VectorXd& x, std::int64_t t0_ns) {
  const traj::Trajectory scaled = minco_.trajectory(x, t0_ns);
  return traj::Trajectory(t0_ns, scaled.durations(), scaled.coeffs() * scale_.cwiseInverse().asDiagonal());
}

DvsSolution optimize_dvs(const DvsHead& head, const DvsHead& tail, const Eigen::MatrixXd& q0, const Eigen::VectorXd& T0,
                         const DvsLimits& limits, const formation::Formation& formation, const Environment* env,
                         const OptimizerParams& params, std::int64_t t0_ns) {
  DvsObjective f(head, tail, static_cast<int>(T0.size()), limits, formation, env, params);
  Eigen::VectorXd x = f.pack(q0, T0);
  const traj::LbfgsResult result = traj::minimize(std::ref(f), x, params.lbfgs);
  return {f.trajectory(x, t0_ns), result};
}

}  // namespace dg::guidance
