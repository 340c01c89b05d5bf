#pragma once
// A dg-launch mission run by a test: its run folder, its log, and what every mission must show.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/child.hpp"
#include "support/file.hpp"

namespace dg::test {

// A run folder of the test's own, removed afterwards.
struct RunDir {
  explicit RunDir(const std::string& tag)
      : path(std::filesystem::temp_directory_path() / ("dg-launch-" + tag + "-" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
  }
  ~RunDir() {
    std::filesystem::remove_all(path);
    std::filesystem::remove(log());
  }
  std::string log() const { return path.string() + ".log"; }
  std::filesystem::path path;
};

// The last lines of every process's log in a run folder: what a failed mission's test prints,
// since the folder goes with the test.
inline std::string process_logs(const RunDir& dir, std::size_t lines = 25) {
  std::string out;
  if (!std::filesystem::is_directory(dir.path / "logs")) return out;
  std::vector<std::filesystem::path> logs;
  for (const auto& f : std::filesystem::directory_iterator(dir.path / "logs"))
    if (f.path().extension() == ".log") logs.push_back(f.path());
  std::sort(logs.begin(), logs.end());
  for (const auto& f : logs) {
    const std::string text = slurp(f);
    std::size_t from = text.size(), breaks = 0;  // back to the start of its last `lines` lines
    while (from > 0 && !(text[from - 1] == '\n' && from < text.size() && ++breaks == lines)) --from;
    out += "--- " + f.filename().string() + "\n" + text.substr(from);
    if (!text.empty() && text.back() != '\n') out += '\n';
  }
  return out;
}

// Waits for a mission's dg-launch and checks what every mission run must show: exit code 0 and a
// metrics.json with success and no collision. Returns the metrics (not an object when there are
// none) and dg-launch's log.
inline std::pair<nlohmann::json, std::string> finished_mission(Child& launch, const RunDir& dir,
                                                               std::chrono::seconds timeout) {
  const auto code = launch.wait(timeout);
  const std::string log = slurp(dir.log());
  EXPECT_TRUE(code) << "dg-launch still running:\n" << log;
  EXPECT_EQ(code.value_or(-1), 0) << log << process_logs(dir);
  const nlohmann::json metrics = nlohmann::json::parse(slurp(dir.path / "metrics.json"), nullptr, false);
  EXPECT_TRUE(metrics.is_object()) << "no metrics.json:\n" << log;
  if (metrics.is_object()) {
    EXPECT_TRUE(metrics["success"].get<bool>()) << metrics.dump();
    EXPECT_EQ(metrics["collisions"]["obstacle"], 0);
    EXPECT_EQ(metrics["collisions"]["agent"], 0);
  }
  return {metrics, log};
}

// The wall-clock time of the first log line containing `what` (spdlog's "[HH:MM:SS.mmm]"), in s,
// at or after `after` (a time of the same clock).
inline std::optional<double> logged_at(const std::string& log, const std::string& what,
                                       double after = -std::numeric_limits<double>::infinity()) {
  for (auto at = log.find(what); at != std::string::npos; at = log.find(what, at + what.size())) {
    const auto line = log.rfind('\n', at);
    int h = 0, m = 0;
    double sec = 0.0;
    if (std::sscanf(log.c_str() + (line == std::string::npos ? 0 : line + 1), "[%d:%d:%lf]", &h, &m, &sec) != 3)
      continue;
    const double t = 3600.0 * h + 60.0 * m + sec;
    if (t >= after) return t;
  }
  return std::nullopt;
}

}  // namespace dg::test
