#include "netem/netns.hpp"

#include <fcntl.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "util/process.hpp"

namespace dg::netem {

namespace {

// $DG_NETNS, else the source tree's, else the installed one.
std::string script_path() {
  const char* env = std::getenv("DG_NETNS");
  if (env && *env) return env;
  for (const char* p : {DG_SOURCE_NETNS, "/usr/share/deformguide/netem/dg-netns"})
    if (std::filesystem::exists(p)) return p;
  throw std::runtime_error(std::string("deploy/netem/dg-netns not found (tried ") + DG_SOURCE_NETNS +
                           ", /usr/share/deformguide/netem/dg-netns; set DG_NETNS)");
}

}  // namespace

Netns::Netns(const std::string& stem, const std::string& profile, int drones, const std::string& log_dir)
    : script_(script_path()), prefix_(stem + std::to_string(getpid())) {
  // dg-netem from the same build as this binary.
  setenv("DG_BIN_DIR", std::filesystem::read_symlink("/proc/self/exe").parent_path().c_str(), 1);
  std::vector<std::string> up{script_,
                              "up",
                              prefix_,
                              "--drones",
                              std::to_string(drones),
                              "--profile",
                              profile,
                              "--owner",
                              std::to_string(getpid())};
  if (!log_dir.empty()) up.insert(up.end(), {"--log-dir", std::filesystem::absolute(log_dir).string()});
  const int code = util::run_command(up, true);
  if (code != 0)
    throw std::runtime_error(script_ + " up " + prefix_ + " failed (exit code " + std::to_string(code) +
                             "); --link needs root, iproute2 and iptables");
  spdlog::info("link {}: namespaces {}-gs and {}-d1..d{}", profile, prefix_, prefix_, drones);
}

void Netns::enter(const std::string& host) {
  if (original_ns_ < 0) original_ns_ = open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
  const std::string path = "/run/netns/" + prefix_ + "-" + host;
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  const bool entered = original_ns_ >= 0 && fd >= 0 && setns(fd, CLONE_NEWNET) == 0;
  const std::string why = std::strerror(errno);
  if (fd >= 0) close(fd);
  if (!entered) throw std::runtime_error("cannot enter " + path + ": " + why);
}

Netns::~Netns() { leave(); }

void Netns::leave() {
  // Back first: `down` stops every process whose namespace is one of ours.
  if (original_ns_ >= 0) {
    if (setns(original_ns_, CLONE_NEWNET) != 0) spdlog::error("cannot return to the original network namespace");
    close(original_ns_);
    original_ns_ = -1;
  }
  if (util::run_command({script_, "down", prefix_}, true) != 0) spdlog::error("{} down {} failed", script_, prefix_);
}

std::vector<std::string> Netns::exec_in(const std::string& host) const {
  // A full path: supervisors exec without a PATH search.
  std::string ip = "ip";
  for (const char* dir : {"/usr/sbin", "/sbin", "/usr/bin", "/bin"})
    if (access((std::string(dir) + "/ip").c_str(), X_OK) == 0) {
      ip = std::string(dir) + "/ip";
      break;
    }
  return {ip, "netns", "exec", prefix_ + "-" + host};
}

}  // namespace dg::netem
