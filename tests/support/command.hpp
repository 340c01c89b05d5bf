#pragma once
// A command line run by a test as a user would type it, stdout and stderr together: what the
// binaries print and their exit codes are part of what the tests check.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace dg::test {

struct CommandResult {
  int code = -1;  // the exit code; -1 when it could not start or died of a signal
  std::string printed;
};

inline CommandResult run_command_line(const std::string& command) {
  CommandResult r;
  FILE* out = popen((command + " 2>&1").c_str(), "r");
  if (!out) return r;
  std::array<char, 256> buf;
  while (fgets(buf.data(), buf.size(), out)) r.printed += buf.data();
  const int status = pclose(out);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace dg::test
