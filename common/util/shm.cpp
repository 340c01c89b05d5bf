#include "util/shm.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

namespace dg::util {

namespace fs = std::filesystem;

std::set<std::string> dds_shm_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("fastrtps_", 0) == 0 || name.rfind("fast_datasharing_", 0) == 0 ||
        name.rfind("sem.fastrtps_", 0) == 0)
      out.insert(name);
  }
  return out;
}

std::set<std::string> shm_held(bool but_this_one) {
  const std::string self = std::to_string(getpid());
  const std::string dir = "/dev/shm/";
  std::set<std::string> held;
  const auto add = [&](const std::string& path) {
    if (path.compare(0, dir.size(), dir) == 0) held.insert(path.substr(dir.size()));
  };
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos || (but_this_one && pid == self)) continue;
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", fd_ec))
      add(fs::read_symlink(fd.path(), fd_ec).string());
    std::ifstream maps(proc.path() / "maps");
    for (std::string line; std::getline(maps, line);)
      if (const auto at = line.find(dir); at != std::string::npos) add(line.substr(at));
  }
  return held;
}

namespace {
// The port of fastrtps_port<N>, fastrtps_port<N>_el, sem.fastrtps_port<N>_mutex; -1 for other files.
int port_of(const std::string& name) {
  const std::string tag = "fastrtps_port";
  const auto at = name.find(tag);
  if (at == std::string::npos) return -1;
  try {
    return std::stoi(name.substr(at + tag.size()));
  } catch (const std::exception&) {
    return -1;
  }
}
}  // namespace

std::set<std::string> stale_dds_shm(const std::set<std::string>& before, int domain, bool but_this_one) {
  const int first_port = 7400 + 250 * domain;
  const auto held = shm_held(but_this_one);
  std::set<std::string> stale;
  for (const auto& name : dds_shm_files()) {
    const int port = port_of(name);
    if (port >= 0 && (port < first_port || port >= first_port + 250)) continue;
    if (!before.count(name) && !held.count(name)) stale.insert(name);
  }
  return stale;
}

std::set<std::string> remove_stale_dds_shm(const std::set<std::string>& before, int domain, bool but_this_one) {
  std::set<std::string> removed;
  for (const auto& name : stale_dds_shm(before, domain, but_this_one)) {
    std::error_code ec;
    if (fs::remove("/dev/shm/" + name, ec)) removed.insert(name);
  }
  return removed;
}

}  // namespace dg::util
