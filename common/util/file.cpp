#include "util/file.hpp"

#include <spdlog/spdlog.h>

#include <fstream>

namespace dg::util {

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  file.close();
  if (!file) spdlog::error("cannot write {}", path);
  return static_cast<bool>(file);
}

}  // namespace dg::util
