#pragma once
// The narrow-gap benchmark (paper V-B, Table III; issue 8) behind `dg-bench gap` and its ctest: a
// formation 3.5 m wide flies from 7 m before a wall with a gap to 7 m past it, in the in-process
// runner, under each formation method on the very same trials.
//
// A trial is seeded from (seed, width, trial) alone, so every method meets the same worlds and
// starts, and trial k of a cell is the same whichever trials fly beside it (`--seeds A-B` flies
// trials A..B, `--trials N` trials 0..N-1): start jitter uniform ±0.2 m per agent in x and y, the gap centre uniform
// ±0.3 m in y, wall thickness uniform 0.3–0.6 m. Fixed: the wall at x = 0, the start centroid (-7, 0, 1.5), the goal
// (7, 0, 1.5) (the wall spans z 0..4 m, so flying over it is no way out), r_a 0.2 m, h 1.5,
// v_max 2 m/s, a_max 7 m/s², a 30 s limit. Success and t_f are design.md §7's (runner Summary).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "params/params.hpp"
#include "runner/mission.hpp"
#include "scenario/scenario.hpp"

namespace dg::gapbench {

enum class Method {
  Dg,     // the full system: DVS with scale and affine deformation
  Scale,  // DVS with alpha = 1
  Vrb,    // rigid virtual structure: r and alpha fixed
  Sf,     // no guidance: the graph-Laplacian formation cost along a global path (Agent::plan_to_goal)
};
const char* to_string(Method method);
std::optional<Method> parse_method(const std::string& name);

// "diamond4" (4 agents) or "hexagon" (7); throws std::invalid_argument for another name.
scenario::Scenario gap_scenario(const std::string& formation, double width, std::uint64_t seed, std::uint64_t trial);
runner::RunOptions method_options(Method method);

struct GapSetup {
  std::string formation = "diamond4";
  std::vector<double> widths = {3.2, 2.8, 2.4, 2.0, 1.6, 1.4, 1.2};
  int trials = 50;
  std::uint64_t first_trial = 0;  // the trials flown are first_trial .. first_trial + trials - 1
  std::vector<Method> methods = {Method::Dg, Method::Vrb, Method::Scale, Method::Sf};
  std::uint64_t seed = 1;
  int jobs = 1;         // threads, each running whole missions
  std::string out_dir;  // non-empty: every mission's run folder (dg-run --out) in DIR/METHOD-SCENARIO
  params::Params params = params::defaults();  // what every trial flies (dg-bench gap --params)
  std::optional<sim::Level> disturbance;       // dg-bench gap --disturbance; default sim::kDefaultLevel
};

// One method at one width over all trials.
struct Cell {
  Method method = Method::Dg;
  double width = 0.0;
  int trials = 0, successes = 0;
  int timed = 0;  // successes with a t_f (formed at the goal); t_f_mean and t_f_std are over these
  double t_f_mean = 0.0, t_f_std = 0.0;
  // Worst over all trials, failed ones included: a collision shows as < r_a / < 2 r_a.
  double min_clearance = 0.0, min_agent_distance = 0.0;
  double success_rate() const { return trials ? static_cast<double>(successes) / trials : 0.0; }
};

// Cells width by width, in the methods' order within a width. Whatever `jobs`, the same numbers.
// progress(done, total) after every mission, from the thread that ran it, one call at a time.
std::vector<Cell> run_gap(const GapSetup& setup, const std::function<void(int, int)>& progress = {});

}  // namespace dg::gapbench
