#pragma once
// What every dg-bench subcommand does the same way: a target's verdict, and at the end the JSON file
// asked for with --json.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

inline const char* verdict(bool met) { return met ? "met" : "NOT MET"; }

// Writes `out` to `path` (nothing for an empty path). Returns the exit code: 0, or 1 with a message.
inline int write_json(const std::string& path, const nlohmann::json& out, const char* bench) {
  if (path.empty()) return 0;
  std::ofstream file(path);
  if (!(file << out.dump(2) << "\n")) {
    std::fprintf(stderr, "dg-bench %s: cannot write %s\n", bench, path.c_str());
    return 1;
  }
  return 0;
}
