// dg-paas-solve: what a formation shape becomes for n agents (PAAS, paper III-A), for a person to
// look at or to feed a plot. Agents 0..n-1 stand at --positions (a JSON list of [x, y, z], one per
// agent, metres) or at seeded random positions in a box around the origin as wide as the formation;
// the slots are placed at the origin with the formation's own scale r and α = 1.
//
// --json prints one object:
//   {shape, n, r0, r, l_min, l_s, d_z, energy, min_spacing,
//    layers: [{z, area, count}],
//    slots: [{agent, layer, x, y, z, shape_x, shape_y}]}
// x, y, z: the slot's offset from the DVS centre at scale r (metres; z is the layer height, never
// scaled); shape_x, shape_y: the same point in the shape's own coordinates; area: in the shape's own
// units²; energy: discrete CVT energy of the unit-radius shape; min_spacing: smallest 3-D slot
// distance (≥ l_s). Without --json the same as a table.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <random>

#include "limits/limits.hpp"
#include "formation/paas.hpp"
#include "util/process.hpp"

using namespace dg::formation;

namespace {

std::string builtin_list() {
  std::string s;
  for (const auto& name : builtin_shape_names()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

std::vector<Eigen::Vector3d> read_positions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded()) throw std::runtime_error(path + ": not valid JSON");
  if (!doc.is_array()) throw std::runtime_error(path + ": expected a JSON list of [x, y, z]");
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const nlohmann::json& p = doc[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw std::runtime_error(path + ": [" + std::to_string(i) + "]: expected [x, y, z]");
    out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return out;
}

std::vector<Eigen::Vector3d> random_positions(int n, double half_width, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-half_width, half_width), z(-0.5, 0.5);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) out.emplace_back(xy(rng), xy(rng), z(rng));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dg-paas-solve: partition, scale and assign a formation shape for n agents"};
  std::string shape_arg, positions_file;
  int n = 0;
  unsigned seed = 1;
  bool json = false;
  double d_z = kDefaultLayerSpacing;
  FormationParams params;
  app.add_option("--shape", shape_arg, "built-in shape (" + builtin_list() + ") or YAML shape file")->required();
  app.add_option("--n", n, "number of agents")->required()->check(CLI::Range(1, dg::limits::kMaxAgents));
  app.add_option("--r-agent", params.r_agent, "agent radius r_a, m")->capture_default_str();
  app.add_option("--h", params.h, "spacing factor h >= 1: l_s = 2 h r_a")->capture_default_str();
  app.add_option("--d-z", d_z, "layer spacing of sliced solids, m")->capture_default_str();
  app.add_option("--positions", positions_file, "JSON list of [x, y, z] current positions, one per agent");
  app.add_option("--seed", seed, "seed of the random positions")->capture_default_str();
  app.add_flag("--json", json, "print JSON");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;

  try {
    const Shape shape = load_shape(shape_arg, d_z);
    Formation formation = make_formation(shape, n, params);
    const std::vector<Eigen::Vector3d> positions =
        positions_file.empty() ? random_positions(n, formation.r, seed) : read_positions(positions_file);
    std::vector<int> agents(positions.size());
    for (std::size_t i = 0; i < agents.size(); ++i) agents[i] = static_cast<int>(i);
    if (static_cast<int>(agents.size()) != n)
      throw std::runtime_error(positions_file + ": " + std::to_string(agents.size()) + " positions for --n " +
                               std::to_string(n));
    const double spacing = min_spacing(formation);
    const Assignment a = assign(std::move(formation), agents, positions);

    if (!json) {
      std::printf("%s, %d agents: r0 = %g, r = %.4f m, l_min = %.5f, l_s = %.3f m, min spacing = %.4f m\n",
                  shape.name().c_str(), n, a.r0, a.r, a.l_min, a.l_s, spacing);
      for (const LayerSummary& l : a.layers)
        std::printf("  layer z = %+.3f m  area %.6g  count %d\n", l.z, l.area, l.count);
      std::printf("%6s %5s %9s %9s %7s %11s %11s\n", "agent", "layer", "x", "y", "z", "shape_x", "shape_y");
      for (const Slot& sl : a.slots) {
        const Eigen::Vector3d p = slot_world(a, sl, {});  // undeformed, about the origin
        std::printf("%6d %5d %9.4f %9.4f %7.3f %11.5g %11.5g\n", sl.agent, sl.layer, p.x(), p.y(), p.z(),
                    sl.shape_xy.x(), sl.shape_xy.y());
      }
      return 0;
    }
    nlohmann::json out = {{"shape", shape.name()},
                          {"n", n},
                          {"r0", a.r0},
                          {"r", a.r},
                          {"l_min", a.l_min},
                          {"l_s", a.l_s},
                          {"d_z", d_z},
                          {"energy", a.energy},
                          {"min_spacing", spacing},
                          {"layers", nlohmann::json::array()},
                          {"slots", nlohmann::json::array()}};
    for (const LayerSummary& l : a.layers) out["layers"].push_back({{"z", l.z}, {"area", l.area}, {"count", l.count}});
    for (const Slot& sl : a.slots) {
      const Eigen::Vector3d p = slot_world(a, sl, {});
      out["slots"].push_back({{"agent", sl.agent},
                              {"layer", sl.layer},
                              {"x", p.x()},
                              {"y", p.y()},
                              {"z", p.z()},
                              {"shape_x", sl.shape_xy.x()},
                              {"shape_y", sl.shape_xy.y()}});
    }
    std::printf("%s\n", out.dump(2).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dg-paas-solve: %s\n", e.what());
    return 1;
  }
  return 0;
}
