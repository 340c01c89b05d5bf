#pragma once
// The agent's penalty terms beyond the dynamic limits [paper III-D, design.md §4.5], as
// traj::PenaltyTerm for traj::SampledPenalty. Every term reads the sample time as seconds since the
// plan start t0_ns (the objective runs with sample_t0 = 0) and converts to the other clocks by an
// integer difference first, so mission-clock magnitudes cost no precision.
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

#include "traj/penalty.hpp"
#include "traj/trajectory.hpp"

namespace dg::planner {

class SwarmIndex;  // planner/swarm_index.hpp

// Position and velocity at one instant.
struct Motion {
  Eigen::Vector3d p, v;
};

// Full state at one instant: where a plan starts. Spell out Eigen::Vector3d::Zero(): a braced {} does
// not zero an Eigen vector.
struct State {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
};

// p_{i,f}: this agent's slot on the DVS trajectory at epoch_ns + t seconds, with its velocity, which
// must be the exact time derivative of the position (J_f's gradient through the durations uses it).
// The time is split so the callee can subtract integer stamps before converting to seconds.
using SlotFunction = std::function<Motion(std::int64_t epoch_ns, double t)>;

// Signed distance to the nearest obstacle surface (m) and its gradient into *gradient when given,
// e.g. [&map](const Eigen::Vector3d& p, Eigen::Vector3d* g) { return map.distance(p, g); }.
using DistanceFunction = std::function<double(const Eigen::Vector3d& p, Eigen::Vector3d* gradient)>;

// Motion of a 3-D trajectory t seconds after its t0. Past the end it continues at the final velocity:
// another agent's broadcast plan is older than ours, so the tail of our horizon always reaches past it,
// and the agent does fly on (a plan that ends at rest holds still). Before t0 it holds the start
// position. Throws std::invalid_argument unless traj is 3-D and non-empty.
Motion motion(const traj::Trajectory& traj, double t);

// An upper bound of |v| over the whole trajectory (and past its ends), from the coefficients.
double speed_bound(const traj::Trajectory& traj);
// Sum of the position jumps between consecutive pieces: none in a MINCO plan, but a received plan
// is not trusted to be continuous. With speed_bound, how far the trajectory can be from a sample.
double position_jumps(const traj::Trajectory& traj);

// A slot that is a 3-D trajectory with an absolute t0 (tests, or a slot path sampled by the caller).
SlotFunction slot_of(traj::Trajectory traj);

// Slot p_ic on a DVS trajectory [paper III-B, design.md §4.2]: p_{i,f} = formation::Dvs::slot, with its
// exact time derivative. Outside the DVS trajectory's span the state is held (velocity 0):
// it ends at its goal. A non-positive alpha yields NaN, which the planner treats as no usable slot.
// Throws std::invalid_argument unless dvs is non-empty 5-D, p_ic finite and r0 > 0.
SlotFunction dvs_slot(traj::Trajectory dvs, const Eigen::Vector3d& p_ic, double r0);

// Distance between two agents in the downwash metric: the ellipsoid's z semi-axis is `downwash`
// times the horizontal one, sqrt(dx^2 + dy^2 + (dz / downwash)^2). downwash >= 1, so it never exceeds
// the Euclidean distance and a clearance in this metric implies the same Euclidean clearance.
double swarm_distance(const Eigen::Vector3d& d, double downwash);

// J_f [paper eq. J_f], the paper's sum over stamps j as the sampled integral (the weight is per second
// of horizon), with the square softened into a pseudo-Huber loss of scale delta:
//   w_f 2 delta^2 (sqrt(1 + |e|^2 / delta^2) - 1),  e = p(t) - p_{i,f}(t),
// which is w_f |e|^2 near the slot but grows linearly beyond delta. Far from its slot (joining, or a
// slot faster than v_max) a square would outweigh every limit and no plan would pass the check.
traj::PenaltyTerm formation_term(SlotFunction slot, std::int64_t t0_ns, double weight, double delta);

// J_o density w_o cubic(clearance - d(p)), clearance = r_a + margin.
traj::PenaltyTerm obstacle_term(DistanceFunction distance, double clearance, double weight);

// J_s density w_s sum_k cubic(c^2 - |E (p(t) - p_k(t))|^2) over the other agents' plans at the same
// absolute time, E = diag(1, 1, 1/downwash), c = 2 r_a + margin: every plan in `others` but self's.
// The squared form has no singularity at coincidence. The other agents move with t, so the term
// reports dP/dt (exact chain rule through the durations). Each sample asks `others`, which must
// outlive the term, for the plans within c of it horizontally (the downwash metric never exceeds
// that), and sums them in id order, the order of others.plans(): the same bits as over every plan,
// as the rest add exactly nothing. Every position of another agent's plan the term computes adds one
// to *evaluations when given: the work of the term, which grows with the agents it cannot rule out.
traj::PenaltyTerm swarm_term(const SwarmIndex& others, int self, std::int64_t t0_ns, double clearance, double downwash,
                             double weight, std::uint64_t* evaluations = nullptr);

}  // namespace dg::planner
