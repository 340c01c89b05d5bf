// dg-latency as its users run it: a ping-pong between two processes on loopback (a domain of the
// test's own), then nothing left behind — no echo process, no shared-memory segment.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "latency/stats.hpp"
#include "support/child.hpp"
#include "support/file.hpp"
#include "util/shm.hpp"

using namespace dg;
using dg::test::slurp;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// dg-latency with stdout and stderr in files of the test's own.
class Invocation {
 public:
  explicit Invocation(std::vector<std::string> args) {
    const std::string exe = std::string(DG_BIN_DIR) + "/dg-latency";
    const auto dir = std::filesystem::temp_directory_path() / ("dg-latency-test-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    static int n = 0;
    out_ = (dir / ("out" + std::to_string(++n))).string();
    err_ = out_ + ".err";
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Invocation() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    std::error_code ec;  // the directory goes with the last invocation's files
    std::filesystem::remove(out_, ec);
    std::filesystem::remove(err_, ec);
    std::filesystem::remove(std::filesystem::path(out_).parent_path(), ec);
  }
  // Exit code, or -1 if it had to be killed after `timeout`.
  int wait(std::chrono::milliseconds timeout = 20s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) return -1;
      std::this_thread::sleep_for(10ms);
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  void signal(int sig) const { kill(pid_, sig); }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }
  // The echo child's pid from the log, 0 until it was started.
  pid_t echo_pid() const {
    std::smatch m;
    const std::string e = err();
    return std::regex_search(e, m, std::regex("echo peer started as a separate process, pid (\\d+)"))
               ? static_cast<pid_t>(std::stoi(m[1]))
               : 0;
  }

 private:
  pid_t pid_ = -1;
  std::string out_, err_;
};

bool gone(pid_t pid) { return kill(pid, 0) == -1 && errno == ESRCH; }

}  // namespace

TEST(LatencyStats, NearestRankPercentilesAreMeasuredValues) {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);
  const auto r = latency::summarize(500, v, 1, 2);
  EXPECT_EQ(r.samples, 20);
  EXPECT_EQ(r.lost, 1);
  EXPECT_EQ(r.mismatched, 2);
  EXPECT_DOUBLE_EQ(r.min_ms, 1);
  EXPECT_DOUBLE_EQ(r.max_ms, 20);
  EXPECT_DOUBLE_EQ(r.avg_ms, 10.5);
  EXPECT_DOUBLE_EQ(r.p50_ms, 10);  // rank ceil(0.5 * 20) = 10
  EXPECT_DOUBLE_EQ(r.p99_ms, 20);  // rank ceil(0.99 * 20) = 20: the max
}

TEST(LatencyStats, NoSampleGivesNullsInJsonAndDashesInTheTable) {
  const auto r = latency::summarize(100, {}, 5, 0);
  EXPECT_TRUE(std::isnan(r.p50_ms));
  const auto j = latency::to_json({r});
  EXPECT_TRUE(j[0]["p50_ms"].is_null());
  EXPECT_EQ(j[0]["lost"], 5);
  EXPECT_NE(latency::table({r}).find("       -"), std::string::npos);
}

TEST(LatencyStats, ConfiguredLatencyIsTheDelayPlusSerializationAtTheRate) {
  EXPECT_DOUBLE_EQ(latency::configured_ms(10, 0, 5000), 10);
  // 5000 points: 60 130 B at 50 Mbit/s take 9.62 ms.
  EXPECT_NEAR(latency::configured_ms(25, 50, 5000), 25 + 60130 * 8 / 50e3, 1e-9);
  // The median decides: one descheduled round trip (30 ms) does not.
  const auto near = latency::summarize(100, {10.5, 10.7, 30}, 0, 0), far = latency::summarize(100, {11.5}, 0, 0);
  EXPECT_TRUE(latency::within_10pct(near, 10));
  EXPECT_FALSE(latency::within_10pct(far, 10));
  EXPECT_FALSE(latency::within_10pct(latency::summarize(100, {}, 3, 0), 10));
  const auto t = latency::link_table({near, far}, 10, 0);
  EXPECT_NE(t.find("+7.0 %  yes"), std::string::npos) << t;  // p50 10.7
  EXPECT_NE(t.find("+15.0 %  no"), std::string::npos) << t;
}

TEST(LatencyStats, SvgHasTheBandTheMedianLineAndAMarkerPerSize) {
  const auto svg = latency::svg({latency::summarize(100, {0.1, 0.2}, 0, 0), latency::summarize(2000, {0.3, 0.5}, 0, 0)},
                                "a <title>");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("<polygon"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("a &lt;title&gt;"), std::string::npos);
  std::size_t markers = 0;
  for (auto at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++markers;
  EXPECT_EQ(markers, 3u);  // two sizes and the legend's
}

TEST(LatencyTool, LoopbackPingPongMeasuresEverySizeAndLeavesNothingBehind) {
  test::private_domain(60);
  const auto shm_before = util::dds_shm_files();
  const std::string json_path =
      std::filesystem::temp_directory_path() / ("dg-latency-" + std::to_string(getpid()) + ".json");
  Invocation run({"--points", "100,2000", "--samples", "10", "--json", json_path});
  ASSERT_EQ(run.wait(), 0) << run.err();
  const pid_t echo = run.echo_pid();
  ASSERT_GT(echo, 0) << run.err();
  EXPECT_TRUE(gone(echo)) << "echo peer " << echo << " still there";
  EXPECT_NE(run.out().find("round trip / 2"), std::string::npos) << run.out();

  const json rows = json::parse(slurp(json_path));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["points"], 100);
  EXPECT_EQ(rows[1]["points"], 2000);
  for (const auto& r : rows) {
    EXPECT_EQ(r["samples"], 10) << r;
    EXPECT_EQ(r["lost"], 0) << r;
    const double mn = r["min_ms"], p50 = r["p50_ms"], p99 = r["p99_ms"], mx = r["max_ms"], avg = r["avg_ms"];
    EXPECT_GT(mn, 0) << r;
    EXPECT_LE(mn, p50) << r;
    EXPECT_LE(p50, p99) << r;
    EXPECT_LE(p99, mx) << r;
    EXPECT_LE(mn, avg) << r;
    EXPECT_LE(avg, mx) << r;
  }
  std::filesystem::remove(json_path);

  // A DDS test running beside this one (ctest -j) holds its own files, and its domain's port files
  // may outlive it.
  const auto left = util::stale_dds_shm(shm_before, std::atoi(std::getenv("DG_DOMAIN")));
  EXPECT_TRUE(left.empty()) << "shared memory left in /dev/shm: " << testing::PrintToString(left);
}

// Both peers secured with a keystore of the run's own, which is gone afterwards; every pong comes
// back (the overhead against plain: docs/security.md).
TEST(LatencyTool, SecuredPeersPingPongWithAKeystoreOfTheirOwn) {
  test::private_domain(61);
  const auto keystores = [] {
    std::set<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator("/tmp"))
      if (e.path().filename().string().rfind("dg-latency-keys-", 0) == 0) out.insert(e.path());
    return out;
  };
  const auto before = keystores();
  Invocation run({"--points", "100", "--samples", "10", "--secure"});
  ASSERT_EQ(run.wait(), 0) << run.err();
  EXPECT_NE(run.out().find("secured"), std::string::npos) << run.out();
  EXPECT_EQ(run.err().find("DDS-Security off"), std::string::npos) << run.err();  // pinger and echo
  EXPECT_EQ(run.out().find("no pong"), std::string::npos) << run.out();
  EXPECT_EQ(keystores(), before);
}

TEST(LatencyTool, SigtermStopsThePingerAndItsEcho) {
  test::private_domain(70);
  Invocation run({"--points", "100", "--samples", "1000000"});
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (run.echo_pid() == 0 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(20ms);
  const pid_t echo = run.echo_pid();
  ASSERT_GT(echo, 0) << run.err();
  std::this_thread::sleep_for(1500ms);  // discovery done, pings flowing
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(5s), 1) << run.err();  // interrupted: no results
  EXPECT_NE(run.err().find("interrupted"), std::string::npos) << run.err();
  EXPECT_TRUE(gone(echo));
}

TEST(LatencyTool, UnknownLinksAndAnExternalEchoOverALinkExitWith2) {
  Invocation unknown({"--link", "5g"});
  EXPECT_EQ(unknown.wait(), 2);
  EXPECT_NE(unknown.err().find("unknown link profile; known: none, 5g-good"), std::string::npos) << unknown.err();
  Invocation external({"--link", "5g-busy", "--external-echo"});
  EXPECT_EQ(external.wait(), 2);
  EXPECT_NE(external.err().find("--external-echo needs --link none"), std::string::npos) << external.err();
}

TEST(LatencyTool, CloudsAboveTheSampleCapTravelInPartsAndComeBackWhole) {
  test::private_domain(80);
  const std::string json_path =
      std::filesystem::temp_directory_path() / ("dg-latency-parts-" + std::to_string(getpid()) + ".json");
  Invocation run({"--points", "5000", "--samples", "5", "--json", json_path});
  ASSERT_EQ(run.wait(), 0) << run.err();
  const json rows = json::parse(slurp(json_path));
  std::filesystem::remove(json_path);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["points"], 5000);
  EXPECT_EQ(rows[0]["samples"], 5) << rows;
  EXPECT_EQ(rows[0]["mismatched"], 0) << rows;  // every part of a cloud was matched to it
}

TEST(LatencyTool, BadCloudSizesExitWith2) {
  for (const char* bad : {"0", "-5", "20001", "100,abc", "1e3", ""}) {
    Invocation run({"--points=" + std::string(bad)});
    EXPECT_EQ(run.wait(), 2) << bad;
    EXPECT_NE(run.err().find("--points"), std::string::npos) << bad << ": " << run.err();
  }
}
