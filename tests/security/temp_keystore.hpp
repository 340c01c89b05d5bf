#pragma once
// A temporary keystore made by dg-keys itself, removed at the end of the test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/command.hpp"

namespace dg::test {

inline CommandResult dg_keys(const std::string& args) {
  return run_command_line(std::string(DG_BIN_DIR) + "/dg-keys " + args);
}

struct TempKeystore {
  explicit TempKeystore(const std::string& tag)
      : dir((std::filesystem::temp_directory_path() / ("dg-keys-" + tag + "-" + std::to_string(getpid()))).string()) {
    std::filesystem::remove_all(dir);
    const auto r = dg_keys("init " + dir);
    EXPECT_EQ(r.code, 0) << r.printed;
  }
  ~TempKeystore() { std::filesystem::remove_all(dir); }
  void enroll(const std::string& args) const {
    const auto r = dg_keys("enroll " + dir + " " + args);
    ASSERT_EQ(r.code, 0) << r.printed;
  }
  std::string dir;
};

}  // namespace dg::test
