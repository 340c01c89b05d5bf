// Link emulation as users run it, in network namespaces the test creates: dg-latency --link
// 5g-good measures the profile's one-way delay, and afterwards — also after a SIGTERM or a SIGKILL
// mid-way — no namespace, emulator or rule of ours is left, and the root namespace is as before.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support/file.hpp"

extern char** environ;

using namespace std::chrono_literals;

namespace {

// A shell command's stdout; its exit code in `code`.
std::string sh(const std::string& cmd, int* code = nullptr) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  if (code) *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::string netns() { return DG_NETNS; }

// What the test must not change in the root namespace: interfaces, addresses, routes, rules.
std::string root_state() {
  return sh(
      "ip -o link | sed 's/ qlen [0-9]*//'; ip -o addr; ip route; ip -6 route; "
      "iptables-save 2>/dev/null | grep -v '^[#:]'; iptables-legacy-save 2>/dev/null | grep -v '^[#:]'");
}

std::string namespaces_with(const std::string& prefix) {
  return sh("ip netns list | awk '{print $1}' | grep '^" + prefix + "-' || true");
}

// Running, not merely a zombie waiting for init (the emulators are orphans once dg-netns returns).
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
}

std::vector<pid_t> pids_in(const std::string& ns) {
  std::vector<pid_t> out;
  std::istringstream in(sh("ip netns pids " + ns + " 2>/dev/null"));
  for (pid_t p; in >> p;) out.push_back(p);
  return out;
}

class Netem : public testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "link emulation needs root (network namespaces, iptables)";
    if (!std::filesystem::exists("/proc/net/netfilter/nfnetlink_queue"))
      GTEST_SKIP() << "this kernel has no NFQUEUE (nfnetlink_queue)";
    int code = 0;
    sh("command -v iptables >/dev/null", &code);
    if (code != 0) GTEST_SKIP() << "iptables is not installed (deploy/dg setup installs it)";
    setenv("DG_DOMAIN", std::to_string(100 + getpid() % 120).c_str(), 1);
    setenv("DG_NETNS", DG_NETNS, 1);
    before_ = root_state();
  }
  void TearDown() override {
    if (IsSkipped()) return;
    EXPECT_EQ(root_state(), before_) << "the root network namespace changed";
  }
  std::string before_;
};

// dg-latency as a child of the test, its stderr in a file; `prefix` is the topology it brings up.
struct Latency {
  explicit Latency(std::vector<std::string> args) {
    err_path =
        (std::filesystem::temp_directory_path() / ("dg-netem-test-" + std::to_string(getpid()) + ".err")).string();
    const std::string exe = std::string(DG_BIN_DIR) + "/dg-latency";
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    prefix = "dgl" + std::to_string(pid);
  }
  ~Latency() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
    sh(netns() + " down " + prefix);
    std::filesystem::remove(err_path);
  }
  bool started_echo(std::chrono::seconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (err().find("echo peer started") == std::string::npos) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(50ms);
    }
    return true;
  }
  bool exited_within(std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (waitpid(pid, nullptr, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(50ms);
    }
    pid = -1;
    return true;
  }
  std::string err() const { return dg::test::slurp(err_path); }
  pid_t pid = -1;
  std::string err_path, prefix;
};

}  // namespace

TEST_F(Netem, FiveGGoodGivesTenMillisecondsOneWayAndLeavesNothing) {
  const std::string json_path =
      std::filesystem::temp_directory_path() / ("dg-netem-" + std::to_string(getpid()) + ".json");
  int code = -1;
  const std::string out = sh(std::string(DG_BIN_DIR) + "/dg-latency --points 100 --samples 20 --link 5g-good --json " +
                                 json_path + " --log-level warn; echo exit=$?",
                             &code);
  ASSERT_NE(out.find("exit=0"), std::string::npos) << out;
  EXPECT_NE(out.find("link 5g-good (10 ± 3 ms one way, 0.1 % loss)"), std::string::npos) << out;
  std::ifstream in(json_path);
  const auto rows = nlohmann::json::parse(in);
  std::filesystem::remove(json_path);
  ASSERT_EQ(rows.size(), 1u);
  // The emulator's correctness, not our code's speed: a generous band around 10 ms.
  EXPECT_GE(rows[0]["samples"].get<int>(), 18) << rows;  // 0.1 % loss: a lost ping is rare
  EXPECT_GE(rows[0]["p50_ms"].get<double>(), 8.0) << rows;
  EXPECT_LE(rows[0]["p50_ms"].get<double>(), 14.0) << rows;
  EXPECT_GE(rows[0]["min_ms"].get<double>(), 7.0) << rows;  // nothing faster than the band
  EXPECT_EQ(rows[0]["configured_ms"].get<double>(), 10.0) << rows;
  EXPECT_EQ(sh("ls /run/dg-netns 2>/dev/null | grep '^dgl' || true"), "");
}

TEST_F(Netem, SigtermMidwayRemovesTheTopology) {
  Latency run({"--points", "100", "--samples", "1000000", "--link", "5g-good"});
  ASSERT_TRUE(run.started_echo(20s)) << run.err();
  ASSERT_NE(namespaces_with(run.prefix), "") << run.err();
  const auto emulators = pids_in(run.prefix + "-d1");
  ASSERT_FALSE(emulators.empty());
  std::this_thread::sleep_for(1s);  // pings crossing the link
  kill(run.pid, SIGTERM);
  ASSERT_TRUE(run.exited_within(15s)) << run.err();
  EXPECT_EQ(namespaces_with(run.prefix), "") << run.err();
  EXPECT_FALSE(std::filesystem::exists("/run/dg-netns/" + run.prefix));
  for (pid_t p : emulators) EXPECT_FALSE(alive(p)) << "process " << p << " of " << run.prefix << "-d1 still runs";
}

TEST_F(Netem, AfterASigkillCleanRemovesTheOrphans) {
  Latency run({"--points", "100", "--samples", "1000000", "--link", "5g-good"});
  ASSERT_TRUE(run.started_echo(20s)) << run.err();
  const auto emulators = pids_in(run.prefix + "-gs");
  ASSERT_FALSE(emulators.empty()) << run.err();
  kill(run.pid, SIGKILL);  // no destructor runs: the topology stays behind its dead owner
  ASSERT_TRUE(run.exited_within(5s));
  ASSERT_NE(namespaces_with(run.prefix), "");
  int code = -1;
  sh(netns() + " clean 2>&1", &code);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(namespaces_with(run.prefix), "");
  for (pid_t p : emulators) EXPECT_FALSE(alive(p)) << "emulator " << p << " still runs";
}

TEST_F(Netem, TopologyToolPrintsItsHostsAndTheEmulatorRemovesItsRuleOnSigterm) {
  const std::string prefix = "dgt" + std::to_string(getpid());
  int code = -1;
  const std::string hosts =
      sh(netns() + " up " + prefix + " --drones 2 --profile 5g-busy --owner " + std::to_string(getpid()), &code);
  ASSERT_EQ(code, 0);
  EXPECT_EQ(hosts, prefix + "-gs\n" + prefix + "-d1\n" + prefix + "-d2\n");
  const std::string rule = "iptables -S OUTPUT | grep -c NFQUEUE";
  EXPECT_EQ(sh(netns() + " exec " + prefix + " d2 " + rule), "1\n");
  EXPECT_EQ(sh(netns() + " exec " + prefix + " d1 ip -o -4 addr show eth0 | awk '{print $4}'"), "10.213.0.11/24\n");
  // The drone's emulator alone, stopped as dg-netns down stops it: its rule goes, the namespace stays.
  const auto pids = pids_in(prefix + "-d2");
  ASSERT_EQ(pids.size(), 1u);
  kill(pids[0], SIGTERM);
  for (int i = 0; i < 100 && alive(pids[0]); ++i) std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(alive(pids[0]));
  EXPECT_EQ(sh(netns() + " exec " + prefix + " d2 " + rule), "0\n");
  EXPECT_NE(sh(std::string("cat /run/dg-netns/") + prefix + "/dg-netem-d2.log"), "");
  EXPECT_NE(sh(std::string("cat /run/dg-netns/") + prefix + "/dg-netem-d2.log").find("packets passed"),
            std::string::npos);
  sh(netns() + " down " + prefix, &code);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(namespaces_with(prefix), "");
}
