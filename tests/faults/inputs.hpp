#pragma once
// Input files for the fault tests: a valid scenario each test changes one thing of, written to a
// folder of the test's own, and what loading it says.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "scenario/scenario.hpp"
#include "util/yaml.hpp"

namespace dg::test {

// Hexagon of 7 through a gap; the square's layers and the events are there to be changed.
inline const std::string kScenario = R"(
name: faults
seed: 7
agents: {count: 7, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-7, 0, 1.5], formation: hexagon, width: 3.5}}
formation: {shape: hexagon, h: 1.5}
world:
  bounds: [[-20, -10, 0], [20, 10, 4]]
  obstacles:
    - {type: gap_wall, x: 0.0, width: 2.0, thickness: 0.4, center_y: 0.0}
goal: [7, 0, 1.5]
events:
  - {t: 5.0, join: [{id: 20, at: [-10, 5, 1.5]}]}
limits: {time: 60}
)";

inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test text lacks '" + from + "'");
  return text.replace(at, from.size(), to);
}

// A folder of the test's own, removed afterwards.
struct Folder {
  Folder()
      : path(std::filesystem::temp_directory_path() /
             ("dg-faults-" + std::to_string(getpid()) + "-" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::create_directories(path);
  }
  ~Folder() { std::filesystem::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string file = (path / name).string();
    std::ofstream(file) << text;
    return file;
  }
  std::filesystem::path path;
};

// What `load` throws as util::ConfigError ("" if nothing), and how long it took.
struct Refusal {
  std::string message;
  double seconds = 0;
};
inline Refusal refusal(const std::function<void()>& load) {
  const auto t0 = std::chrono::steady_clock::now();
  Refusal r;
  try {
    load();
  } catch (const util::ConfigError& e) {
    r.message = e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}
inline std::string load_error(const std::string& file) {
  return refusal([&] { scenario::load_scenario(file); }).message;
}

// This test process's peak resident memory, MB (each ctest entry is its own process).
inline double peak_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

}  // namespace dg::test
