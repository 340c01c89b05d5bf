#include "launch/supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

namespace dg::launch {

std::string ExitStatus::describe() const {
  if (signal) return "signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit " + std::to_string(code);
}

Supervisor::Supervisor(std::vector<std::string> env, std::string log_dir)
    : env_(std::move(env)), log_dir_(std::move(log_dir)) {}

Supervisor::~Supervisor() {
  std::vector<std::size_t> all(processes_.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  stop(all, std::chrono::steady_clock::now() + std::chrono::seconds(1));
}

const Process& Supervisor::start(const std::string& name, const std::vector<std::string>& argv,
                                 const std::vector<std::string>& env, int nice) {
  const std::string log = log_dir_ + "/" + name + ".log";
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(log + ": " + std::strerror(errno));
  // Everything the child needs is built before fork: after it, only async-signal-safe calls.
  std::vector<char*> args, envp;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (const auto& e : env_) envp.push_back(const_cast<char*>(e.c_str()));
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = getpid();

  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // dg-launch died before prctl took effect
    // dg-launch's handlers do not survive exec, but its signal mask would.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, STDIN_FILENO);
    execve(args[0], args.data(), envp.data());
    const char msg[] = "dg-launch: exec failed\n";
    (void)!write(STDERR_FILENO, msg, sizeof msg - 1);
    _exit(127);
  }
  const int fork_errno = errno;
  close(fd);
  if (pid < 0) throw std::runtime_error(name + ": fork: " + std::strerror(fork_errno));
  setpgid(pid, pid);  // also here, so that a signal to the group right after start reaches it
  if (nice != 0 && setpriority(PRIO_PROCESS, static_cast<id_t>(pid), nice) != 0)
    spdlog::warn("{}: cannot set its nice value to {} ({}): it runs at 0", name, nice, std::strerror(errno));
  processes_.push_back({name, pid, log, env, std::nullopt, 0.0, 0.0});
  return processes_.back();
}

bool Supervisor::reap_one(std::size_t i, bool block) {
  Process& p = processes_[i];
  if (p.exit) return false;
  int status = 0;
  rusage usage{};
  const pid_t r = wait4(p.pid, &status, block ? 0 : WNOHANG, &usage);
  if (r != p.pid) return false;
  ExitStatus e;
  if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  p.exit = e;
  p.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  p.cpu_seconds = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  return true;
}

std::vector<std::size_t> Supervisor::reap() {
  std::vector<std::size_t> ended;
  for (std::size_t i = 0; i < processes_.size(); ++i)
    if (reap_one(i, false)) ended.push_back(i);
  return ended;
}

void Supervisor::signal(std::size_t i, int sig) {
  if (!processes_.at(i).exit) ::kill(-processes_[i].pid, sig);
}

void Supervisor::stop(const std::vector<std::size_t>& indices, std::chrono::steady_clock::time_point deadline) {
  // The group is the child's own (setpgid above): whatever it started goes with it.
  for (std::size_t i : indices)
    if (!processes_[i].exit) ::kill(-processes_[i].pid, SIGTERM);
  for (;;) {
    bool all_ended = true;
    for (std::size_t i : indices) {
      reap_one(i, false);
      if (!processes_[i].exit) all_ended = false;
    }
    if (all_ended || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (std::size_t i : indices) {
    if (processes_[i].exit) continue;
    ::kill(-processes_[i].pid, SIGKILL);
    reap_one(i, true);
  }
}

nlohmann::json Supervisor::to_json() const {
  auto out = nlohmann::json::array();
  for (const auto& p : processes_) {
    nlohmann::json exit = nullptr;
    if (p.exit) exit = {{"code", p.exit->code}, {"signal", p.exit->signal}};
    out.push_back({{"name", p.name},
                   {"pid", p.pid},
                   {"env", p.env},
                   {"exit", exit},
                   {"max_rss_mb", p.max_rss_mb},
                   {"cpu_seconds", p.cpu_seconds},
                   {"log", p.log}});
  }
  return out;
}

}  // namespace dg::launch
