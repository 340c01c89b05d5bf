#include "report/assets.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dg::report {

std::string share_dir() {
  if (const char* dir = std::getenv("DG_SHARE_DIR"); dir && *dir) return dir;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the running executable (/proc/self/exe); set DG_SHARE_DIR");
  return (exe.parent_path().parent_path() / "share" / "deformguide").string();
}

std::string read_asset(const std::string& name) {
  const std::string path = (std::filesystem::path(share_dir()) / name).string();
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(path + ": missing (build the dg-report target, which makes it, or set DG_SHARE_DIR)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace dg::report
