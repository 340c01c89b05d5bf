// Every topic's type and QoS across two processes: this test writes, a `dg-ctl echo` child process
// reads, both pinned to loopback (profile "local") on a domain of their own.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "dds/node.hpp"
#include "msgs/json.hpp"
#include "samples.hpp"
#include "support/child.hpp"
#include "support/file.hpp"
#include "support/shm_cleanup.hpp"

using namespace dg;
namespace t = dg::test;
using nlohmann::json;

namespace {

// The child: `dg-ctl echo TOPIC --count N`, its stdout read line by line.
class Echo {
 public:
  Echo(const std::string& topic, int count, double timeout_s = 30) {
    const std::string cmd = std::string("exec ") + DG_BIN_DIR + "/dg-ctl --log-level warn echo " + topic + " --count " +
                            std::to_string(count) + " --timeout " + std::to_string(timeout_s);
    pipe_ = popen(cmd.c_str(), "r");
  }
  ~Echo() {
    if (pipe_) pclose(pipe_);
  }
  // Reads until the child exits; returns its lines as JSON and sets exit_code.
  std::vector<json> finish() {
    std::vector<json> out;
    std::string line;
    char buf[65536];
    while (fgets(buf, sizeof buf, pipe_)) {
      line += buf;
      if (!line.empty() && line.back() == '\n') {
        out.push_back(json::parse(line));
        line.clear();
      }
    }
    exit_code = WEXITSTATUS(pclose(pipe_));
    pipe_ = nullptr;
    return out;
  }
  int exit_code = -1;

 private:
  FILE* pipe_ = nullptr;
};

class Transport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // A domain of our own, loopback only: a domain from the pid alone was now and then a dg-launch
    // test's, whose dg-record then heard this suite's 10 000 joins.
    test::private_domain(0);
  }
  dds::Participant node{dds::NodeOptions("test-transport", msg::SENDER_TEST)};
};

// Transient local, keep last 1: a reader that starts after two samples were written gets the last.
template <class M, dds::Topic T>
void late_joiner_gets_last(dds::Participant& node, dds::TopicTag<M, T> topic, M first, M last) {
  auto writer = node.writer(topic);
  ASSERT_TRUE(writer->write(first));
  ASSERT_TRUE(writer->write(last));
  Echo echo(dds::info(topic).name, 1);
  const auto lines = echo.finish();
  ASSERT_EQ(echo.exit_code, 0) << dds::info(topic).name;
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], msgs::to_json(last)) << dds::info(topic).name;
}

}  // namespace

TEST_F(Transport, TransientLocalLateJoinerReceivesLastSample) {
  late_joiner_gets_last(node, dds::topic::FormationShape, t::shape(0), t::shape(1));
  late_joiner_gets_last(node, dds::topic::FormationAssignment, t::assignment(0), t::assignment(1, 100));
  late_joiner_gets_last(node, dds::topic::Dvs, t::dvs_trajectory(0), t::dvs_trajectory(1, 20));
  late_joiner_gets_last(node, dds::topic::MissionGoal, t::goal(0), t::goal(1));
  late_joiner_gets_last(node, dds::topic::OccupancyMap, t::occupancy_map(0), t::occupancy_map(1));
}

TEST_F(Transport, ReliableTrajectoryReachesALiveReader) {
  auto sample = t::agent_trajectory(2, 64);
  auto writer = node.writer(dds::topic::AgentTrajectory, sample.agent());
  Echo echo("dg/agent/trajectory", 1);
  ASSERT_TRUE(writer->wait_for_readers(1, std::chrono::seconds(20)));
  ASSERT_TRUE(writer->write(sample));
  const auto lines = echo.finish();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], msgs::to_json(sample));
}

// A swarm is more than Fast DDS's default of 10 instances: every drone's plan must arrive.
TEST_F(Transport, ReliableTrajectoriesOfThirtyDronesAllArrive) {
  constexpr int kDrones = 30;
  std::vector<std::unique_ptr<dds::Writer<msg::AgentTrajectory>>> writers;
  for (int id = 0; id < kDrones; ++id) writers.push_back(node.writer(dds::topic::AgentTrajectory, id));
  Echo echo("dg/agent/trajectory", kDrones);
  for (const auto& writer : writers) ASSERT_TRUE(writer->wait_for_readers(1, std::chrono::seconds(20)));
  for (int id = 0; id < kDrones; ++id) {
    auto sample = t::agent_trajectory(id);
    sample.agent(id);
    EXPECT_TRUE(writers[id]->write(sample)) << "drone " << id;
  }
  std::set<int> ids;
  for (const auto& line : echo.finish()) ids.insert(line["agent"].get<int>());
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(kDrones));
}

// Best effort may lose the first samples while the reader's side settles; keep sending until the
// child has what it asked for, as a sensor stream would.
template <class M, dds::Topic T>
void best_effort_stream(dds::Participant& node, dds::TopicTag<M, T> topic, M sample) {
  auto writer = node.writer(topic, dds::info(topic).per_drone ? std::optional<int>(sample.agent()) : std::nullopt);
  std::atomic<bool> done{false};
  std::thread sender([&] {
    while (!done) {
      M copy = sample;
      writer->write(copy);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  Echo echo(dds::info(topic).name, 3);
  const auto lines = echo.finish();
  done = true;
  sender.join();
  ASSERT_EQ(echo.exit_code, 0) << dds::info(topic).name;
  ASSERT_EQ(lines.size(), 3u);
  for (auto line : lines) {
    line.erase("header");  // the writer stamps seq and time per sample
    json expected = msgs::to_json(sample);
    expected.erase("header");
    EXPECT_EQ(line, expected) << dds::info(topic).name;
  }
}

TEST_F(Transport, BestEffortSensorStreams) {
  best_effort_stream(node, dds::topic::Odometry, t::odometry(1));
  best_effort_stream(node, dds::topic::Scan, t::cloud(1, 2000));
  best_effort_stream(node, dds::topic::SwarmCloud, t::cloud(2, 500));
}

// A host hears only its own drones' odometry (and scans), a dg-sim only its own drones' plans: the
// others' never reach its process, while a reader of every drone (dg-record, a planner) hears them all.
template <class M, dds::Topic T>
void per_drone_reaches_only_its_hosts(dds::Participant& node, dds::TopicTag<M, T> topic, const M& sample) {
  dds::Participant host(dds::NodeOptions("test-host", msg::SENDER_TEST));
  std::mutex mutex;
  std::set<int> hosted_heard, all_heard;
  auto hosted = host.reader(topic,
                            [&](const M& m) {
                              std::lock_guard<std::mutex> lock(mutex);
                              hosted_heard.insert(m.agent());
                            },
                            {2, 5});
  auto all = host.reader(topic, [&](const M& m) {
    std::lock_guard<std::mutex> lock(mutex);
    all_heard.insert(m.agent());
  });
  std::vector<std::unique_ptr<dds::Writer<M>>> writers;
  for (int id = 1; id <= 5; ++id) writers.push_back(node.writer(topic, id));
  for (int i = 0; i < 300; ++i) {
    for (int id = 1; id <= 5; ++id) {
      M m = sample;
      m.agent(id);
      writers[id - 1]->write(m);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::lock_guard<std::mutex> lock(mutex);
    if (all_heard.size() == 5 && hosted_heard.size() == 2) break;
  }
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(all_heard, (std::set<int>{1, 2, 3, 4, 5})) << dds::info(topic).name;
  EXPECT_EQ(hosted_heard, (std::set<int>{2, 5})) << dds::info(topic).name;
  EXPECT_THROW(node.writer(topic), std::logic_error);
  M someone_else = sample;
  someone_else.agent(3);
  EXPECT_THROW(writers[0]->write(someone_else), std::logic_error);  // drone 1's writer
}

TEST_F(Transport, PerDroneTopicReachesOnlyTheHostsOfThatDrone) {
  per_drone_reaches_only_its_hosts(node, dds::topic::Odometry, t::odometry());
  per_drone_reaches_only_its_hosts(node, dds::topic::AgentTrajectory, t::agent_trajectory());
  dds::Participant host(dds::NodeOptions("test-host", msg::SENDER_TEST));
  EXPECT_THROW(host.reader(dds::topic::MissionGoal, [](const msg::MissionGoal&) {}, {1}), std::logic_error);
}

// Two missions on neighbouring domains stay apart: with the initial peers reaching past a domain's
// 250 ports, a mission on domain d was heard on d + 1 (local.xml).
TEST_F(Transport, TheNextDomainDoesNotHearThisOne) {
  dds::NodeOptions next("test-next-domain", msg::SENDER_TEST);
  next.domain = node.domain() + 1;
  dds::Participant neighbour(next);
  std::atomic<int> heard{0};
  auto reader = neighbour.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    if (m.agent() == 777) ++heard;
  });
  dds::Participant same(dds::NodeOptions("test-same-domain", msg::SENDER_TEST));
  std::atomic<int> heard_here{0};
  auto here = same.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    if (m.agent() == 777) ++heard_here;
  });
  auto writer = node.writer(dds::topic::AgentTrajectory, 777);
  for (int i = 0; i < 150 && heard_here == 0; ++i) {
    auto sample = t::agent_trajectory(1);
    sample.agent(777);
    writer->write(sample);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(heard_here.load(), 0) << "the same domain must hear it";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the next domain's discovery had its chance
  auto sample = t::agent_trajectory(1);
  sample.agent(777);
  writer->write(sample);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(heard.load(), 0) << "domain " << next.domain << " heard domain " << node.domain();
}

// The participant id fixes the ports (and with them the shared-memory port): given in the options or
// as DG_PARTICIPANT_ID, which dg-launch sets for every process; nonsense is refused with its name.
TEST_F(Transport, ParticipantIdFixesThePorts) {
  // Its metatraffic unicast port on 127.0.0.1 (RTPS: 7400 + 250 domain + 10 + 2 id) is taken.
  const auto port_taken = [&](int id) {
    const int s = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(7400 + 250 * node.domain() + 10 + 2 * id));
    const bool taken = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0;
    close(s);
    return taken;
  };
  ASSERT_FALSE(port_taken(50));
  dds::NodeOptions options("test-id", msg::SENDER_TEST);
  options.participant_id = 50;
  dds::Participant fifty(options);
  EXPECT_TRUE(port_taken(50));
  ASSERT_FALSE(port_taken(51));
  setenv("DG_PARTICIPANT_ID", "51", 1);
  dds::Participant fifty_one(dds::NodeOptions("test-id-env", msg::SENDER_TEST));
  EXPECT_TRUE(port_taken(51));
  for (const char* bad : {"5x", "120", "-2"}) {
    setenv("DG_PARTICIPANT_ID", bad, 1);
    try {
      dds::Participant refused(dds::NodeOptions("test-id-bad", msg::SENDER_TEST));
      ADD_FAILURE() << "DG_PARTICIPANT_ID=" << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("DG_PARTICIPANT_ID"), std::string::npos) << e.what();
    }
  }
  unsetenv("DG_PARTICIPANT_ID");
}

// `dg-ctl echo dg/mission/goal` on a participant id of its own, its output in `log`.
std::unique_ptr<t::Child> goal_echo(int participant_id, int count, double timeout_s, const std::string& log) {
  setenv("DG_PARTICIPANT_ID", std::to_string(participant_id).c_str(), 1);
  auto child = std::make_unique<t::Child>(
      "dg-ctl",
      std::vector<std::string>{"--log-level", "warn", "echo", dds::info(dds::topic::MissionGoal).name, "--count",
                               std::to_string(count), "--timeout", std::to_string(timeout_s)},
      log);
  unsetenv("DG_PARTICIPANT_ID");
  return child;
}

// Why dg-launch starts a restarted service on a participant id never used before. A reader killed
// with SIGKILL while it waits leaves its shared-memory port behind; a new process on the same
// participant id (the first free one, as Fast DDS picks) finds it dead, deletes and recreates it,
// while the writer keeps pushing into the deleted segment: that reader never hears the
// transient-local goal, as a restarted dg-guidance once did not. On a fresh id it hears it at once.
// Whether the killed reader was waiting is up to the scheduler, so the stranding is printed, not
// asserted (stranded in about half the runs here).
TEST(TransportRestart, AReaderStartedAfterAKillOnAFreshParticipantIdHearsTheGoal) {
  t::private_domain(7);
  // Not a Transport case: no participant of this process may outlive the writer below, so that
  // the cleanup can take what this process still maps (Fast DDS keeps the killed reader's segment).
  const t::ShmCleanup cleanup(t::ShmCleanup::kAlsoOurs);
  const std::string dir = ::testing::TempDir() + "/dg-transport-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  auto last = t::goal(1);
  {
    dds::Participant node(dds::NodeOptions("test-goal-writer", msg::SENDER_TEST));
    auto writer = node.writer(dds::topic::MissionGoal);
    auto goal = t::goal(0);
    ASSERT_TRUE(writer->write(goal));
    {
      auto killed = goal_echo(40, 2, 30, dir + "/killed.log");
      ASSERT_TRUE(writer->wait_for_readers(1, std::chrono::seconds(10)));
      ASSERT_TRUE(writer->wait_for_acks(std::chrono::seconds(10)));
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // idle, waiting on its port
      killed->signal(SIGKILL);
      killed->wait(std::chrono::seconds(5));
    }
    ASSERT_TRUE(writer->write(last));
    auto same_id = goal_echo(40, 1, 3, dir + "/same-id.log");
    std::printf("on the killed reader's participant id: %s\n",
                same_id->wait(std::chrono::seconds(10)) == 0 ? "heard the goal" : "stranded, never heard the goal");
    auto fresh_id = goal_echo(41, 1, 10, dir + "/fresh-id.log");
    ASSERT_EQ(fresh_id->wait(std::chrono::seconds(15)), 0) << "on a fresh participant id it never heard the goal";
  }
  std::ifstream in(dir + "/fresh-id.log");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(json::parse(line), msgs::to_json(last));
  in.close();
  std::filesystem::remove_all(dir);
}

// A reader whose process stops for 4 s (SIGSTOP: a starved CPU, a swapping host; the fault tests
// stall a service for 3 s) hears, once it goes on, the sample sent meanwhile. Every process with the
// reader's shared-memory port open checks that its listener wakes within Fast DDS's health-check
// timeout (1 s); past it the port is marked broken and the reader rebuilds it when it goes on, which
// this prints. That rebuild is where Fast DDS 2.9.1 can race (decisions.md D57).
TEST(TransportStall, AReaderStopped4sHearsTheSampleSentMeanwhileWhenItGoesOn) {
  t::private_domain(9);
  const t::ShmCleanup cleanup;
  const std::string log = ::testing::TempDir() + "/dg-transport-stall-" + std::to_string(getpid()) + ".log";
  dds::Participant node(dds::NodeOptions("test-stall-writer", msg::SENDER_TEST));
  auto writer = node.writer(dds::topic::MissionGoal);
  t::Child echo(
      "dg-ctl",
      {"--log-level", "debug", "echo", dds::info(dds::topic::MissionGoal).name, "--count", "2", "--timeout", "30"},
      log);
  ASSERT_TRUE(writer->wait_for_readers(1, std::chrono::seconds(10)));
  auto first = t::goal(1), second = t::goal(3);
  ASSERT_TRUE(writer->write(first));
  ASSERT_TRUE(writer->wait_for_acks(std::chrono::seconds(10)));
  echo.signal(SIGSTOP);
  ASSERT_TRUE(writer->write(second));
  std::this_thread::sleep_for(std::chrono::seconds(4));
  echo.signal(SIGCONT);
  EXPECT_EQ(echo.wait(std::chrono::seconds(15)).value_or(-2), 0) << t::slurp(log);
  const std::string text = t::slurp(log);
  EXPECT_NE(text.find(msgs::to_json(second).dump()), std::string::npos) << text;
  std::printf("the stopped reader's port: %s\n",
              text.find("SHM Listener") == std::string::npos ? "kept" : "marked broken and rebuilt");
  std::filesystem::remove(log);
}

TEST_F(Transport, KeepAllEventTopicLosesNoneOfTenThousandEvents) {
  constexpr int kEvents = 10000;
  auto writer = node.writer(dds::topic::SwarmEvent);
  Echo echo("dg/swarm/event", kEvents, 120);
  ASSERT_TRUE(writer->wait_for_readers(1, std::chrono::seconds(20)));
  for (int k = 0; k < kEvents; ++k) {
    auto e = t::join_event(k);
    // Reliable keep-all blocks (up to 100 ms) when the reader is behind; it must never refuse.
    ASSERT_TRUE(writer->write(e)) << "event " << k;
  }
  const auto lines = echo.finish();
  ASSERT_EQ(echo.exit_code, 0);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kEvents));
  for (int k = 0; k < kEvents; ++k) ASSERT_EQ(lines[k]["event_id"], 1000 + k) << "order broken at " << k;
}

TEST_F(Transport, KeepAllEventTopicReplaysEveryEventToALateJoiner) {
  auto writer = node.writer(dds::topic::SwarmEvent);
  for (int k = 0; k < 50; ++k) {
    auto e = t::join_event(k);
    ASSERT_TRUE(writer->write(e));
  }
  Echo echo("dg/swarm/event", 50);
  const auto lines = echo.finish();
  ASSERT_EQ(lines.size(), 50u);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(lines[k]["event_id"], 1000 + k);
}

TEST_F(Transport, ReaderDropsAndCountsInvalidSamples) {
  std::atomic<int> delivered{0};
  dds::Participant other(dds::NodeOptions("test-reader", msg::SENDER_TEST));
  auto reader = other.reader(dds::topic::MissionGoal, [&](const msg::MissionGoal& g) {
    EXPECT_TRUE(std::isfinite(g.position().x()));
    ++delivered;
  });
  auto writer = node.writer(dds::topic::MissionGoal);
  ASSERT_TRUE(writer->wait_for_readers(1, std::chrono::seconds(20)));
  auto bad = t::goal();
  bad.position().x(std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(writer->write(bad));
  // Keep last 1: the bad sample must reach the reader before the good one replaces it.
  ASSERT_TRUE(writer->wait_for_acks(std::chrono::seconds(10)));
  auto good = t::goal(1);
  ASSERT_TRUE(writer->write(good));
  ASSERT_TRUE(writer->wait_for_acks(std::chrono::seconds(10)));
  for (int i = 0; i < 200 && reader->accepted() + reader->dropped() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(reader->dropped(), 1u);
  EXPECT_EQ(reader->accepted(), 1u);
  EXPECT_EQ(delivered.load(), 1);
}

TEST(Profiles, EveryShippedProfileLoads) {
  for (const char* profile : {"local", "lan", "5g"}) EXPECT_NO_THROW(dds::load_profile(profile)) << profile;
}

TEST(Profiles, UnknownProfileNamesWhatWasTried) {
  try {
    dds::load_profile("nope");
    FAIL() << "an unknown profile must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.xml"), std::string::npos) << e.what();
  }
}
