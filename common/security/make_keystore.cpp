#include "security/make_keystore.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "util/process.hpp"

namespace dg::security {

bool make_keystore(const std::string& keys_tool, const std::string& dir,
                   const std::vector<std::vector<std::string>>& enrollments, const std::string& log) {
  const auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), keys_tool);
    if (util::run_command_logged(args, log) == 0) return true;
    spdlog::error("--secure: {} failed; see {}", fmt::join(args, " "), log);
    return false;
  };
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);  // an earlier run's keys in a reused folder
  if (!run({"init", dir}) || !run({"governance", dir})) return false;
  for (const std::vector<std::string>& e : enrollments) {
    std::vector<std::string> args = {"enroll", dir};
    args.insert(args.end(), e.begin(), e.end());
    if (!run(args)) return false;
  }
  return true;
}

}  // namespace dg::security
