#include "gap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>

#include "formation/paas.hpp"
#include "util/parallel.hpp"
#include "util/seed.hpp"

namespace dg::gapbench {

namespace {

constexpr double kStartWidth = 3.5;  // m, the formation's y-extent, desired and at the start
constexpr double kRunUp = 7.0;       // m from the gap to the start and to the goal centroid
constexpr double kHeight = 1.5;      // m, start and goal
constexpr double kJitter = 0.2, kGapOffset = 0.3, kThicknessMin = 0.3, kThicknessMax = 0.6;

const std::map<std::string, int> kAgents = {{"diamond4", 4}, {"hexagon", 7}};

// The width enters in mm so that 1.6 from a command line and 1.6 from code give one trial.
std::uint64_t trial_seed(std::uint64_t seed, double width, std::uint64_t trial) {
  using util::splitmix64;
  return splitmix64(splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(std::llround(1e3 * width))) ^ trial);
}

}  // namespace

const char* to_string(Method method) {
  switch (method) {
    case Method::Dg:
      return "dg";
    case Method::Scale:
      return "scale";
    case Method::Vrb:
      return "vrb";
    case Method::Sf:
      return "sf";
  }
  return "unknown";
}

std::optional<Method> parse_method(const std::string& name) {
  for (Method m : {Method::Dg, Method::Scale, Method::Vrb, Method::Sf})
    if (name == to_string(m)) return m;
  return std::nullopt;
}

scenario::Scenario gap_scenario(const std::string& formation, double width, std::uint64_t seed, std::uint64_t trial) {
  const auto count = kAgents.find(formation);
  if (count == kAgents.end()) throw std::invalid_argument("gap benchmark: no formation '" + formation + "'");
  const std::uint64_t seed_of_trial = trial_seed(seed, width, trial);
  std::mt19937_64 rng(seed_of_trial);
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  sim::World world(Eigen::AlignedBox3d(Eigen::Vector3d(-12, -8, 0), Eigen::Vector3d(12, 8, 4)));
  const double thickness = uniform(kThicknessMin, kThicknessMax);
  world.add(sim::GapWall{0.0, width, thickness, uniform(-kGapOffset, kGapOffset)});

  char name[80];
  std::snprintf(name, sizeof name, "%s-gap%.2f-trial%llu", formation.c_str(), width,
                static_cast<unsigned long long>(trial));
  scenario::Scenario sc{name,
                        "",
                        seed_of_trial,
                        1.0,
                        scenario::AgentSpec{count->second, 0.2, 2.0, 7.0},
                        {},
                        formation::load_shape(formation),
                        1.5,
                        kStartWidth,
                        std::move(world),
                        Eigen::Vector3d(kRunUp, 0.0, kHeight),
                        {},
                        30.0,
                        params::defaults()};
  sc.start = scenario::formation_positions(
      formation::make_formation(sc.shape, sc.agents.count, sc.formation_params(sc.agents.radius)),
      Eigen::Vector3d(-kRunUp, 0.0, kHeight), kStartWidth);
  for (Eigen::Vector3d& p : sc.start) p += Eigen::Vector3d(uniform(-kJitter, kJitter), uniform(-kJitter, kJitter), 0.0);
  return sc;
}

runner::RunOptions method_options(Method method) {
  runner::RunOptions o;
  o.threads = 1;  // the trials run side by side instead
  switch (method) {
    case Method::Dg:
      break;
    case Method::Scale:
      o.deform.affine = false;
      break;
    case Method::Vrb:
      o.deform = {false, false};
      break;
    case Method::Sf:
      o.formation = runner::FormationMethod::Laplacian;
      break;
  }
  return o;
}

std::vector<Cell> run_gap(const GapSetup& setup, const std::function<void(int, int)>& progress) {
  struct Job {
    std::size_t width, method;
    std::uint64_t trial;
  };
  std::vector<Job> jobs;
  for (std::size_t w = 0; w < setup.widths.size(); ++w)
    for (int t = 0; t < setup.trials; ++t)
      for (std::size_t m = 0; m < setup.methods.size(); ++m) jobs.push_back({w, m, setup.first_trial + t});

  std::vector<metrics::Summary> results(jobs.size());
  std::mutex progress_mutex;
  int done = 0;
  util::WorkerPool(setup.jobs).for_each(jobs.size(), [&](std::size_t i) {
    const Job& job = jobs[i];
    const auto sc = gap_scenario(setup.formation, setup.widths[job.width], setup.seed, job.trial);
    runner::RunOptions options = method_options(setup.methods[job.method]);
    options.params = setup.params;
    options.disturbance = setup.disturbance;
    if (!setup.out_dir.empty())
      options.out_dir = setup.out_dir + "/" + to_string(setup.methods[job.method]) + "-" + sc.name;
    results[i] = runner::run_mission(sc, options);
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) progress(done, static_cast<int>(jobs.size()));
  });

  std::vector<Cell> cells;
  for (std::size_t w = 0; w < setup.widths.size(); ++w)
    for (std::size_t m = 0; m < setup.methods.size(); ++m) {
      Cell c;
      c.method = setup.methods[m];
      c.width = setup.widths[w];
      c.min_clearance = c.min_agent_distance = std::numeric_limits<double>::infinity();
      double sum = 0.0, sum2 = 0.0;
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        if (jobs[i].width != w || jobs[i].method != m) continue;
        const metrics::Summary& s = results[i];
        ++c.trials;
        c.min_clearance = std::min(c.min_clearance, s.min_obstacle_clearance);
        c.min_agent_distance = std::min(c.min_agent_distance, s.min_agent_distance);
        if (!s.success) continue;
        ++c.successes;
        if (!s.t_f) continue;
        ++c.timed;
        sum += *s.t_f;
        sum2 += *s.t_f * *s.t_f;
      }
      if (c.timed) {
        c.t_f_mean = sum / c.timed;
        c.t_f_std = std::sqrt(std::max(0.0, sum2 / c.timed - c.t_f_mean * c.t_f_mean));
      }
      cells.push_back(c);
    }
  return cells;
}

}  // namespace dg::gapbench
