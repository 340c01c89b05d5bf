#pragma once
// A file's whole text, for the tests that read what a process wrote.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dg::test {

// The text of `p`; empty when it cannot be read.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace dg::test
