// dg-bench soak: missions between processes under random stalls. Each run is one dg-launch of the
// scenario with one process stopped (SIGSTOP) for a random 0.5-3 s at a random 1-6 s: a service
// (dg-mapper, dg-paas, dg-guidance) or a drone's host (dg-agent). Per run: the verdict, collisions,
// the closest pair, every LEAVE, and whether a drone not on the stopped host was taken as gone (a
// healthy eviction) or any process crashed.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "launch/plan.hpp"
#include "output.hpp"
#include "scenario/scenario.hpp"
#include "util/process.hpp"

using namespace dg;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<json> lines_of(const fs::path& file) {
  std::vector<json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line, nullptr, false));
  return out;
}

}  // namespace

int bench_soak(int argc, char** argv) {
  CLI::App app{"dg-bench soak: missions between processes (dg-launch), each with one random stall"};
  std::string scenario_file = "deploy/scenarios/diamond4-gap1.7.yaml", json_path, out_dir;
  int runs = 30;
  unsigned seed = 1;
  double stall_min = 0.5, stall_max = 3.0, latest = 6.0;
  app.add_option("--scenario", scenario_file, "scenario YAML")->capture_default_str();
  app.add_option("--runs", runs, "missions")->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "of the stalls' process, time and length")->capture_default_str();
  app.add_option("--stall-min", stall_min, "shortest stall, s")->capture_default_str()->check(CLI::Range(0.01, 60.0));
  app.add_option("--stall-max", stall_max, "longest stall, s")->capture_default_str()->check(CLI::Range(0.01, 60.0));
  app.add_option("--latest", latest, "stalls start between 1 s and this mission time, s (diamond4 is done by 9 s)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  app.add_option("--out", out_dir, "keep each run's folder and log here (default: a temporary folder, removed)");
  app.add_option("--json", json_path, "write every run here");
  if (const auto code = util::parse_command_line(app, argc, argv)) return *code;

  const scenario::Scenario sc = scenario::load_scenario(scenario_file);
  launch::PlanOptions po;
  po.scenario_file = fs::absolute(scenario_file).string();
  const launch::Plan plan = launch::make_plan(sc, po);
  std::vector<const launch::ProcessSpec*> targets;  // services and drone hosts; a frozen vehicle is no fault
  for (const launch::ProcessSpec& p : plan.processes)
    if (p.faultable && p.name.rfind("dg-sim", 0) != 0) targets.push_back(&p);

  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const bool keep = !out_dir.empty();
  const fs::path root = keep ? fs::path(out_dir) : fs::temp_directory_path() / ("dg-soak-" + std::to_string(getpid()));
  fs::create_directories(root);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> which(0, targets.size() - 1);
  std::uniform_real_distribution<double> when(1.0, std::min(latest, sc.time_limit)), length(stall_min, stall_max);

  std::printf("%-4s %-28s %-8s %-7s %-8s %-6s %-22s %s\n", "run", "fault", "verdict", "collide", "spacing", "t_f",
              "leaves", "healthy evicted");
  json out = json::array();
  int successes = 0, crashes = 0, healthy_evictions = 0;
  for (int k = 0; k < runs; ++k) {
    const launch::ProcessSpec& target = *targets[which(rng)];
    char fault[128];
    std::snprintf(fault, sizeof fault, "stall:%s@%.2f+%.2f", target.name.c_str(), when(rng), length(rng));
    const fs::path dir = root / ("run-" + std::to_string(k));
    const int code = util::run_command_logged(
        {(bin / "dg-launch").string(), scenario_file, "--fault", fault, "--out", dir.string()}, dir.string() + ".log");
    const json m = json::parse(std::ifstream(dir / "metrics.json"), nullptr, false);
    const bool ok = code == 0 && m.is_object() && m["success"].get<bool>();
    const std::set<int> stopped(target.drones.begin(), target.drones.end());
    std::vector<int> leaves, evicted;
    for (const json& e : lines_of(dir / "events.jsonl"))
      if (e.is_object() && e["kind"] == "leave")
        for (int id : e["agents"]) {
          leaves.push_back(id);
          if (!stopped.count(id)) evicted.push_back(id);
        }
    bool crashed = code != 0 && code != 1;  // -1: dg-launch itself died
    for (const json& p : json::parse(std::ifstream(dir / "processes.json"), nullptr, false))
      crashed = crashed || (p.is_object() && p["exit"].is_object() && p["exit"]["signal"].is_number() &&
                            p["exit"]["signal"].get<int>() != 0 && p["exit"]["signal"].get<int>() != SIGTERM);
    successes += ok;
    crashes += crashed;
    healthy_evictions += !evicted.empty();
    const std::string collide =
        m.is_object() ? m["collisions"]["obstacle"].dump() + "/" + m["collisions"]["agent"].dump() : "-";
    const auto num = [&](const char* key) { return m.is_object() && m[key].is_number() ? m[key].get<double>() : -1.0; };
    std::printf("%-4d %-28s %-8s %-7s %-8.3f %-6.2f %-22s %s%s\n", k, fault, ok ? "success" : "FAILED", collide.c_str(),
                num("min_agent_distance"), num("t_f"), json(leaves).dump().c_str(), json(evicted).dump().c_str(),
                crashed ? " CRASH" : "");
    std::fflush(stdout);
    out.push_back({{"fault", fault},
                   {"exit_code", code},
                   {"success", ok},
                   {"crashed", crashed},
                   {"leaves", leaves},
                   {"healthy_evicted", evicted},
                   {"metrics", m}});
  }
  if (!keep) fs::remove_all(root);
  std::printf("\n%d/%d missions succeeded; %d with a healthy drone taken as gone; %d with a crash (seed %u)\n",
              successes, runs, healthy_evictions, crashes, seed);
  return write_json(json_path, {{"scenario", sc.name}, {"seed", seed}, {"runs", out}}, "soak");
}
