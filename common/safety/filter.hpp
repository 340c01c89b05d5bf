#pragma once
// A control-barrier-function filter on a drone's commanded acceleration: the last line between a
// plan and its vehicle, for when tracking error, a late plan or a neighbour that does not keep to
// its plan would bring two drones, or a drone and an obstacle, closer than they may come.
//
// For each threat q (a neighbour's estimated position and velocity, or a point of the drone's own
// latest scan) with d = p - q at distance s along n = d / s, closing velocity n.(v - v_q), the
// barrier is the braking certificate of Wang, Ames and Egerstedt (IEEE T-RO 2017) for one drone
// braking alone at `brake_accel` (A), the threat keeping its velocity:
//   h = sqrt(2 A (s - D)) + n.(v - v_q)   >= 0: braking at A stops the approach before distance D.
// The filter returns the acceleration nearest the commanded one with dh/dt >= -gamma h -
// accel_margin for every threat, linear in the acceleration (a point, then the projection onto an
// intersection of half-spaces, Dykstra's algorithm). The drone takes the whole avoidance on itself:
// a neighbour may be late, misbehaving or not filtering at all; two filtering drones are then
// doubly safe. Inside D (the certificate has no value there) it pushes straight away at A.
//
// The distances D are where the error budget goes: the estimates the filter sees are off by up to
// the localisation budget each, so D = 2 r_a + 2 e between drones and r_a + e from obstacles (the
// caller's choice, params `safety`).
#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dg::safety {

struct FilterParams {
  double swarm_distance;     // m, D between two drones' estimated centres
  double obstacle_distance;  // m, D between a drone's estimated centre and a scan point
  double brake_accel;        // m/s^2, A: the braking the certificate counts on
  double gamma;              // 1/s: how fast h may fall toward 0
  double accel_margin;       // m/s^2: a disturbance the constraint must beat (wind the loop has not rejected)
  double range;              // m: threats farther than this are not considered
  int max_points;            // the nearest scan points considered
};

// How the filter is sized for a mission and its disturbance level (parameter file, `safety:`).
struct Sizing {
  double sigmas;          // the error budget, in standard deviations of the level's errors
  double gamma;           // 1/s, FilterParams::gamma
  double brake_fraction;  // of the mission's a_max: the braking the certificate counts on
  double range;           // m
  int max_points;
};
// position_sigma: the level's localisation error per drone and axis (drift and white noise, m);
// accel_sigma: its gust (m/s^2). The budget e = sigmas position_sigma widens both distances, and
// sigmas accel_sigma is the disturbance each constraint must beat.
FilterParams size_filter(const Sizing& sizing, double r_a, double a_max, double position_sigma, double accel_sigma);

struct Mover {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
};

struct Filtered {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double correction = 0.0;  // m/s^2, |a - commanded|; 0 when no constraint was active
};

// self: the drone's own estimate; points: its latest scan in the world frame (as it registers
// them). Throws std::invalid_argument on params that are not finite and positive (accel_margin >= 0).
Filtered filter(const Mover& self, const Eigen::Vector3d& commanded, const std::vector<Mover>& neighbours,
                const std::vector<Eigen::Vector3d>& points, const FilterParams& params);

// What the filter did over a mission: how many of its calls changed the command, and by how much at most.
struct FilterStats {
  long calls = 0;
  long activations = 0;
  double max_correction = 0.0;  // m/s^2
  void add(const Filtered& f);
  void add(const FilterStats& other);
};

// What one process last heard of every drone's odometry, filed in cells of `reach` so that a guard
// finds the drones near it without looking at every drone of the swarm.
class Neighbourhood {
 public:
  explicit Neighbourhood(double reach);  // m: the farthest a guard looks
  // An estimate stamped before the one held is ignored, as is one that is not finite.
  void heard(int id, const Mover& estimate, std::int64_t stamp_ns);
  void forget(int id);
  // Every drone but `self` last heard within reach of p, with its id, in id order, carried along its
  // velocity to t_ns over at most max_carry_s.
  void near(int self, const Eigen::Vector3d& p, std::int64_t t_ns, double max_carry_s,
            std::vector<std::pair<int, Mover>>& out) const;

 private:
  struct Heard {
    Mover m;
    std::int64_t stamp_ns;
    std::int64_t cell;
  };
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const;
  static std::int64_t key(const Eigen::Vector3i& cell);  // 21 bits a coordinate
  double reach_;
  std::unordered_map<int, Heard> drones_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

// One drone's filter with what its process heard of the others and the drone's own latest scan.
// The runner and dg-sim each keep one per vehicle and call it from the vehicle's control loop.
class Guard {
 public:
  Guard(FilterParams params, const Neighbourhood& heard, int self, double max_carry_s = 0.2);

  // Keeps the scan's points nearest `origin` (the drone moves little before the next one).
  void on_scan(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3f>& points);

  // The acceleration to fly at t_ns instead of `commanded`, from the drone's own estimate.
  Eigen::Vector3d operator()(const Mover& self, const Eigen::Vector3d& commanded, std::int64_t t_ns);
  const FilterStats& stats() const { return stats_; }

 private:
  FilterParams params_;
  const Neighbourhood& heard_;
  int self_;
  double max_carry_s_;
  std::vector<Eigen::Vector3d> scan_;
  std::vector<std::pair<int, Mover>> near_;  // scratch
  std::vector<Mover> now_;                   // scratch
  FilterStats stats_;
};

// The guards of the drones one process flies (the runner's, or a dg-sim's): each hears every other
// drone's odometry, a drone gone on command is forgotten by all, and what they did adds up over the
// drones gone too. A guard stays where it is while its drone flies: its vehicle holds a pointer.
class GuardSet {
 public:
  explicit GuardSet(FilterParams params);

  Guard& add(int id);   // id's guard, new if it had none
  void remove(int id);  // id is gone on command: its guard goes, every other forgets it
  // Every guard but id's hears id's estimate of stamp_ns.
  void on_odometry(int id, const Mover& estimate, std::int64_t stamp_ns);
  FilterStats stats() const;  // over every drone flown, the gone ones included

 private:
  FilterParams params_;
  // Range + 1 m: what a neighbour may close in before it is heard again, and more. Held apart, where
  // the guards find it when the set is moved.
  std::unique_ptr<Neighbourhood> heard_;
  std::map<int, std::unique_ptr<Guard>> guards_;
  FilterStats gone_;
};

}  // namespace dg::safety
