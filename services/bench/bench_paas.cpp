// dg-bench paas: full PAAS (partition + scale + assign, paper III-A) per shape and agent count from
// seeded random current positions, timed like the paper's Table I, with the quality of each case:
// min spacing vs l_s, every slot inside its polygon, and the CVT energy against the same Lloyd run
// taken to full convergence (untimed).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "limits/limits.hpp"
#include "output.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>

#include "formation/paas.hpp"
#include "util/process.hpp"

using namespace dg::formation;

namespace {

// Paper Table I: maximum PAAS time [ms] on an i7-8700K for n = 20, 40, 60, 80, 100.
const std::map<std::string, std::map<int, double>> kPaperMaxMs = {
    {"triangle", {{20, 37.4}, {40, 59.0}, {60, 82.3}, {80, 102.9}, {100, 130.7}}},
    {"square", {{20, 41.9}, {40, 57.5}, {60, 83.3}, {80, 103.4}, {100, 123.0}}},
    {"pentagram", {{20, 51.1}, {40, 58.6}, {60, 86.4}, {80, 93.6}, {100, 110.5}}},
    {"heart", {{20, 58.8}, {40, 82.7}, {60, 113.8}, {80, 134.5}, {100, 160.7}}},
};
// Issue 3 targets: max time per count.
const std::map<int, double> kTargetMaxMs = {{100, 10.0}, {1000, 300.0}};

double paper_ms(const std::string& shape, int n) {
  const auto s = kPaperMaxMs.find(shape);
  if (s == kPaperMaxMs.end()) return NAN;
  const auto t = s->second.find(n);
  return t == s->second.end() ? NAN : t->second;
}

struct Case {
  std::string shape;
  int n;
  double mean_ms = 0, max_ms = 0, min_spacing = 0, l_s = 0, r = 0, energy = 0, energy_converged = 0;
  bool inside = true;
};

bool all_inside(const Shape& shape, const Assignment& a) {
  bool inside = true;
  for (const Slot& s : a.slots) inside = inside && contains(shape.layers()[s.layer].region, s.shape_xy);
  return inside;
}

Case run_case(const Shape& shape, int n, int repeat, const FormationParams& params) {
  Case c{shape.name(), n};
  std::vector<int> agents(n);
  for (int i = 0; i < n; ++i) agents[i] = i;
  // Agents anywhere in a box about as wide as the formation (r ≈ 0.6·√n·l_s for these shapes).
  const double half_width = 0.6 * std::sqrt(n) * 2 * params.h * params.r_agent;
  for (int rep = 0; rep < repeat; ++rep) {
    std::mt19937 rng(1000003u * rep + n);
    std::uniform_real_distribution<double> xy(-half_width, half_width), z(-1.0, 1.0);
    std::vector<Eigen::Vector3d> positions;
    for (int i = 0; i < n; ++i) positions.emplace_back(xy(rng), xy(rng), z(rng));
    const auto t0 = std::chrono::steady_clock::now();
    const Assignment a = solve_paas(shape, agents, positions, {}, params);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    c.mean_ms += ms / repeat;
    c.max_ms = std::max(c.max_ms, ms);
    if (rep == 0) {  // the partition does not depend on positions: its quality is the same each time
      c.min_spacing = min_spacing(a);
      c.l_s = a.l_s;
      c.r = a.r;
      c.energy = a.energy;
      c.inside = all_inside(shape, a);
    }
  }
  c.energy_converged = converged_energy(shape, n, params);
  return c;
}

std::string cell(double ms) {
  char buf[32];
  if (std::isnan(ms))
    std::snprintf(buf, sizeof buf, "%8s", "-");
  else
    std::snprintf(buf, sizeof buf, "%8.1f", ms);
  return buf;
}

}  // namespace

int bench_paas(int argc, char** argv) {
  CLI::App app{"dg-bench paas: PAAS partition + scale + assign timings and quality (issue 3)"};
  std::vector<std::string> shapes = builtin_shape_names();
  std::vector<int> counts{20, 40, 60, 80, 100, 200, 500, 1000};
  int repeat = 20;
  double d_z = kDefaultLayerSpacing;
  std::string json_path;
  FormationParams params;
  app.add_option("--shapes", shapes, "built-in names or YAML files")->delimiter(',')->capture_default_str();
  app.add_option("--n", counts, "agent counts")
      ->delimiter(',')
      ->check(CLI::Range(1, dg::limits::kMaxAgents))
      ->capture_default_str();
  app.add_option("--repeat", repeat, "runs per case (different random positions)")->capture_default_str();
  app.add_option("--r-agent", params.r_agent, "agent radius r_a, m")->capture_default_str();
  app.add_option("--h", params.h, "spacing factor h >= 1")->capture_default_str();
  app.add_option("--d-z", d_z, "layer spacing of sliced solids, m")->capture_default_str();
  app.add_option("--json", json_path, "write the cases as JSON");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  if (repeat < 1) {
    std::fprintf(stderr, "dg-bench paas: --repeat must be >= 1\n");
    return 2;
  }

  std::vector<Case> cases;
  try {
    std::printf("%-10s %5s %9s %9s %9s %8s %11s %8s %7s %6s %12s %8s\n", "shape", "n", "mean ms", "max ms", "paper ms",
                "target", "min spacing", "l_s", "r m", "inside", "energy", "vs conv");
    for (const std::string& name : shapes) {
      const Shape shape = load_shape(name, d_z);
      for (int n : counts) {
        const Case c = run_case(shape, n, repeat, params);
        const auto target = kTargetMaxMs.find(n);
        std::printf("%-10s %5d %9.2f %9.2f %s %8s %11.4f %8.3f %7.2f %6s %12.5e %+7.3f%%\n", c.shape.c_str(), n,
                    c.mean_ms, c.max_ms, cell(paper_ms(c.shape, n)).c_str(),
                    target == kTargetMaxMs.end() ? "" : (c.max_ms <= target->second ? "met" : "MISSED"), c.min_spacing,
                    c.l_s, c.r, c.inside ? "yes" : "NO", c.energy, 100 * (c.energy / c.energy_converged - 1));
        std::fflush(stdout);
        cases.push_back(c);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dg-bench paas: %s\n", e.what());
    return 1;
  }

  std::printf("\nTable I (max ms over %d runs): ours / paper (i7-8700K)\n%-10s", repeat, "shape");
  for (int n : counts) std::printf(" %15d", n);
  std::printf("\n");
  for (std::size_t k = 0; k < cases.size(); ++k) {  // shape-major: one row per shape
    const Case& c = cases[k];
    if (k % counts.size() == 0) std::printf("%-10s", c.shape.c_str());
    std::printf(" %6.1f /%s", c.max_ms, cell(paper_ms(c.shape, c.n)).c_str());
    if (k % counts.size() == counts.size() - 1) std::printf("\n");
  }
  for (const auto& [n, limit] : kTargetMaxMs) {
    double worst = 0;
    bool measured = false;
    for (const Case& c : cases)
      if (c.n == n) worst = std::max(worst, c.max_ms), measured = true;
    if (measured)
      std::printf("target n = %d: max <= %.0f ms on every shape: %s (worst %.2f ms)\n", n, limit,
                  worst <= limit ? "met" : "MISSED", worst);
  }
  bool quality = true;
  for (const Case& c : cases)
    quality = quality && c.inside && c.min_spacing >= c.l_s * (1 - 1e-9) && c.energy <= 1.01 * c.energy_converged;
  std::printf("quality (inside, min spacing >= l_s, energy within 1%% of converged) on every case: %s\n",
              quality ? "met" : "MISSED");

  nlohmann::json out = nlohmann::json::array();
  for (const Case& c : cases)
    out.push_back({{"shape", c.shape},
                   {"n", c.n},
                   {"mean_ms", c.mean_ms},
                   {"max_ms", c.max_ms},
                   {"min_spacing", c.min_spacing},
                   {"l_s", c.l_s},
                   {"inside", c.inside},
                   {"energy", c.energy},
                   {"energy_converged", c.energy_converged},
                   {"r", c.r}});
  return write_json(json_path, out, "paas");
}
