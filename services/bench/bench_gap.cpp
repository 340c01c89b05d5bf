// dg-bench gap: the narrow-gap benchmark (paper Table III, issue 8; gap.hpp), the paper's layout of
// one row per gap width with r_s and t_f per method, then the worst clearance and spacing, and the
// issue's targets beside the numbers.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "limits/limits.hpp"
#include "gap.hpp"
#include "output.hpp"
#include "util/process.hpp"
#include "util/progress.hpp"

using namespace dg;

namespace {

// "100  7.41±0.03" (r_s %, t_f mean ± std over the successful trials); "-" without a t_f.
std::string rate_and_time(const gapbench::Cell& c) {
  char buf[32];
  if (c.timed)
    std::snprintf(buf, sizeof buf, "%3.0f %5.2f±%.2f", 100.0 * c.success_rate(), c.t_f_mean, c.t_f_std);
  else
    std::snprintf(buf, sizeof buf, "%3.0f %10s", 100.0 * c.success_rate(), "-");
  return buf;
}

// The targets that apply to this cell: empty when none does.
std::string target(const gapbench::Cell& c) {
  constexpr double kTf = 7.6;  // s; the kinematic limit is 7.29 s, the paper reports 7.39-7.48 s
  constexpr double kEps = 1e-9;
  if (c.method == gapbench::Method::Dg && c.width >= 1.6 - kEps) {
    const bool met = c.successes == c.trials && c.timed == c.successes && c.t_f_mean <= kTf + kEps;
    return std::string("dg 100 %, t_f <= 7.6 s: ") + (met ? "met" : "NOT MET");
  }
  if (c.method == gapbench::Method::Dg && std::abs(c.width - 1.4) < kEps)
    return std::string("dg >= 90 %: ") + (c.success_rate() >= 0.9 ? "met" : "NOT MET");
  if (c.method == gapbench::Method::Vrb && std::abs(c.width - 3.2) < kEps)
    return std::string("vrb 100 %: ") + (c.successes == c.trials ? "met" : "NOT MET");
  return {};
}

}  // namespace

int bench_gap(int argc, char** argv) {
  CLI::App app{"dg-bench gap: success rate and flight time through narrow gaps (paper Table III)"};
  gapbench::GapSetup setup;
  std::vector<std::string> methods = {"dg", "vrb", "scale", "sf"};
  std::string json_path;
  app.add_option("--widths", setup.widths, "gap widths, m")->delimiter(',')->capture_default_str();
  auto* trials = app.add_option("--trials", setup.trials, "trials per width and method: trials 0..N-1")
                     ->check(CLI::Range(1, limits::kMaxBenchRuns))
                     ->capture_default_str();
  std::optional<util::SeedRange> seeds;
  util::add_seeds_option(app, seeds,
                         "fly trials A..B (each seeded by --seed, the width and its number) instead of 0..N-1")
      ->excludes(trials);
  app.add_option("--methods", methods, "dg, vrb (rigid), scale (alpha = 1), sf (Laplacian, no guidance)")
      ->delimiter(',')
      ->check(CLI::IsMember({"dg", "vrb", "scale", "sf"}))
      ->capture_default_str();
  app.add_option("--formation", setup.formation, "diamond4 (4 agents) or hexagon (7)")
      ->check(CLI::IsMember({"diamond4", "hexagon"}))
      ->capture_default_str();
  app.add_option("--json", json_path, "write one record per width and method here");
  app.add_option("--out", setup.out_dir, "keep every mission's run folder in DIR/METHOD-SCENARIO (for dg-report)");
  app.add_option("--jobs", setup.jobs, "missions flown at once, one thread each")
      ->check(CLI::Range(1, limits::kMaxThreads))
      ->capture_default_str();
  app.add_option("--seed", setup.seed, "seed of the trials (jitter, gap offset, wall thickness, sensor noise)")
      ->capture_default_str();
  std::string params_file;
  util::add_params_option(app, params_file);
  params::add_disturbance_option(app, setup.disturbance, sim::to_string(sim::kDefaultLevel));
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  setup.params = params::load(params::defaults(), params_file);
  if (seeds) {
    setup.first_trial = seeds->first;
    setup.trials = static_cast<int>(seeds->count());
  }
  setup.methods.clear();
  for (const std::string& m : methods) setup.methods.push_back(*gapbench::parse_method(m));
  spdlog::set_level(spdlog::level::err);  // the table is the output; dg-run shows a run's log

  util::ProgressBar bar("gap");
  const auto cells = gapbench::run_gap(setup, [&bar](int done, int total) {
    bar.update(done, total, std::to_string(done) + "/" + std::to_string(total) + " missions");
  });
  bar.finish();

  const std::size_t n_methods = setup.methods.size();
  const std::string which = seeds ? " (seeds " + util::to_string(*seeds) + ")" : "";
  std::printf("%s, %d trials per cell%s: r_s %% and t_f s (mean±std over the successes)\n%-6s", setup.formation.c_str(),
              setup.trials, which.c_str(), "width");
  for (const auto m : setup.methods) std::printf(" | %-15s", gapbench::to_string(m));
  std::printf("\n");
  for (std::size_t row = 0; row < cells.size(); row += n_methods) {
    std::printf("%-6.2f", cells[row].width);
    for (std::size_t k = 0; k < n_methods; ++k) std::printf(" | %-15s", rate_and_time(cells[row + k]).c_str());
    std::printf("\n");
  }

  std::printf("\nworst over all trials: obstacle clearance / agent distance, m (collision below 0.2 / 0.4)\n%-6s",
              "width");
  for (const auto m : setup.methods) std::printf(" | %-13s", gapbench::to_string(m));
  std::printf("\n");
  for (std::size_t row = 0; row < cells.size(); row += n_methods) {
    std::printf("%-6.2f", cells[row].width);
    for (std::size_t k = 0; k < n_methods; ++k)
      std::printf(" | %5.2f / %5.2f", cells[row + k].min_clearance, cells[row + k].min_agent_distance);
    std::printf("\n");
  }

  std::printf("\ntargets (issue 8):\n");
  bool all = true;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : cells) {
    if (const std::string t = target(c); !t.empty()) {
      std::printf("  %.2f m  %s\n", c.width, t.c_str());
      all = all && t.find("NOT MET") == std::string::npos;
    }
    auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    out.push_back({{"method", gapbench::to_string(c.method)},
                   {"formation", setup.formation},
                   {"width", c.width},
                   {"trials", c.trials},
                   {"seeds", {setup.first_trial, setup.first_trial + setup.trials - 1}},
                   {"success_rate", c.success_rate()},
                   {"t_f_mean", c.timed ? number(c.t_f_mean) : nlohmann::json()},
                   {"t_f_std", c.timed ? number(c.t_f_std) : nlohmann::json()},
                   {"min_clearance", number(c.min_clearance)},
                   {"min_agent_distance", number(c.min_agent_distance)}});
  }
  std::printf("%s\n", all ? "every target that applies is met" : "some targets are NOT MET");
  return write_json(json_path, out, "gap");
}
