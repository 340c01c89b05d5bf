// dg-viz's libraries: the intake feeds the meter in mission time as dg-record needs it, the live
// channels carry what the meter measured at the rates docs/viz.md states, and the server bounds
// what a client that stops reading can cost.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "report/foxglove.hpp"
#include "runner/intake.hpp"
#include "viz/live.hpp"
#include "viz/server.hpp"

namespace {

using namespace dg;
namespace fg = report::foxglove;

struct Published {
  std::size_t channel;
  std::uint64_t t_ns;
  nlohmann::json message;
  std::int64_t origin;
};

struct Capture {
  std::vector<Published> all;
  viz::Publish publish() {
    return [this](std::size_t c, std::uint64_t t, std::string j, std::int64_t o) {
      all.push_back({c, t, nlohmann::json::parse(j), o});
    };
  }
  std::vector<Published> on(std::size_t channel) const {
    std::vector<Published> out;
    for (const auto& p : all)
      if (p.channel == channel) out.push_back(p);
    return out;
  }
};

sim::World open_world() {
  return sim::World(Eigen::AlignedBox3d(Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(10, 10, 5)));
}

formation::SwarmEvent join(std::vector<int> agents) {
  formation::SwarmEvent e;
  e.id = 1ull << 60;  // 64-bit, as util::unique_event_id makes them
  e.kind = formation::SwarmEvent::Kind::Join;
  e.agents = std::move(agents);
  for (std::size_t i = 0; i < e.agents.size(); ++i) e.positions.emplace_back(double(i), 0, 1);
  return e;
}

// Nothing is measured before the first JOIN; then a sample every 10 ms of mission time, each after
// the events heard before it, with the true state where dg-sim publishes it.
TEST(SwarmIntake, SamplesEveryTenMillisecondsFromTheFirstJoin) {
  Capture capture;
  viz::LiveChannels live(0.2, capture.publish());
  runner::MissionMeter meter(open_world(), 0.2, Eigen::Vector3d(5, 0, 1), &live);
  runner::SwarmIntake intake(meter);
  const std::int64_t t0 = 1'000'000'000'000;
  intake.state(0, {t0, {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero()}}, false);
  EXPECT_FALSE(intake.advance(t0));
  EXPECT_FALSE(intake.mission_time(t0));
  intake.event(t0, join({0, 1}));
  intake.state(1, {t0, {Eigen::Vector3d(3, 0, 1), Eigen::Vector3d::Zero()}}, false);
  // The truth replaces drone 0's odometry (which says 0.5 m off), and odometry no longer moves it.
  intake.state(0, {t0, {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d::Zero()}}, true);
  intake.state(0, {t0, {Eigen::Vector3d(1.5, 0, 1), Eigen::Vector3d::Zero()}}, false);
  std::vector<double> sampled;
  const auto t = intake.advance(t0 + 95'000'000, [&](double s) { sampled.push_back(s); });
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.09, 1e-12);
  ASSERT_EQ(sampled.size(), 10u);
  EXPECT_NEAR(sampled[3], 0.03, 1e-12);
  EXPECT_EQ(intake.samples(), 10);
  EXPECT_NEAR(*intake.mission_time(t0 + 500'000'000), 0.5, 1e-12);
  const auto safety = capture.on(fg::kSafety);
  ASSERT_EQ(safety.size(), 2u);  // worst of each five samples
  EXPECT_NEAR(safety[0].message["min_agent_distance"].get<double>(), 2.0, 1e-9);
  const auto events = capture.on(fg::kEvents);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].message["id"].get<std::uint64_t>(), 1ull << 60);
  EXPECT_EQ(events[0].message["kind"], "join");
}

// dg-record opens one more participant for the drones that joined and stayed unheard for its
// window: not for a drone heard, nor one that left on command; one taken as gone may still fly.
TEST(SwarmIntake, UnheardAreTheJoinedNeverHeardForTheWindow) {
  runner::MissionMeter meter(open_world(), 0.2, Eigen::Vector3d(5, 0, 1));
  runner::SwarmIntake intake(meter);
  const std::int64_t t0 = 1'000'000'000'000, s = 1'000'000'000;
  intake.event(t0, join({0, 1, 2, 3}));
  intake.state(0, {t0, {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero()}}, true);
  formation::SwarmEvent leave{2, formation::SwarmEvent::Kind::Leave, {2}, {}};
  intake.event(t0 + s, leave);
  formation::SwarmEvent gone{3, formation::SwarmEvent::Kind::Leave, {3}, {}, formation::kReasonNeverHeard};
  intake.event(t0 + s, gone);
  EXPECT_TRUE(intake.unheard(t0 + 4 * s, 5.0).empty()) << "not 5 s yet";
  EXPECT_EQ(intake.unheard(t0 + 5 * s, 5.0), (std::vector<int>{1, 3}));
  intake.state(1, {t0 + 5 * s, {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d::Zero()}}, false);
  EXPECT_EQ(intake.unheard(t0 + 6 * s, 5.0), std::vector<int>{3});
}

// /drones: the drones the meter says fly, where they are now, a drone gone deleted; /paths: each
// finished second as one scene of every drone's strip, joined to the second before; /safety: the
// worst of five samples.
TEST(LiveChannels, DronesPathsAndTheWorstSafety) {
  Capture capture;
  viz::LiveChannels live(0.2, capture.publish());
  for (int k = 0; k <= 44; ++k) {  // 20 Hz for 2.2 s; drone 1 leaves after 1 s; drone 2 never flies
    const double t = 0.05 * k;
    live.state(t, 0, Eigen::Vector3d(t, 0, 1), Eigen::Vector3d::Zero());
    if (t < 1.0) live.state(t, 1, Eigen::Vector3d(t, 1, 1), Eigen::Vector3d::Zero());
    live.drones(t,
                {{0, {Eigen::Vector3d(t + 0.01, 0, 1), Eigen::Vector3d::Zero()}},
                 {1, {Eigen::Vector3d(t, 1, 1), Eigen::Vector3d::Zero()}},
                 {2, {Eigen::Vector3d(5, 5, 1), Eigen::Vector3d::Zero()}}},
                42);
  }
  const auto drones = capture.on(fg::kDrones);
  ASSERT_EQ(drones.size(), 45u);
  EXPECT_EQ(drones[0].message["entities"].size(), 2u);
  EXPECT_EQ(drones[20].message["entities"].size(), 1u);
  ASSERT_EQ(drones[20].message["deletions"].size(), 1u);
  EXPECT_EQ(drones[20].message["deletions"][0]["id"], "drone/1");
  EXPECT_TRUE(drones[21].message["deletions"].empty());
  EXPECT_EQ(drones.back().origin, 42);
  // Where the drone is now, not where the meter last sampled it.
  EXPECT_NEAR(drones.back().message["entities"][0]["spheres"][0]["pose"]["position"]["x"].get<double>(), 2.21, 1e-9);
  EXPECT_NEAR(drones.back().message["entities"][0]["spheres"][0]["size"]["x"].get<double>(), 0.4, 1e-12);
  const auto paths = capture.on(fg::kPaths);
  ASSERT_EQ(paths.size(), 2u);                         // seconds 0 and 1 are over, 2 is not
  EXPECT_EQ(paths[0].message["entities"].size(), 2u);  // both drones flew in second 0
  EXPECT_EQ(paths[1].message["entities"].size(), 1u);  // only drone 0 in second 1
  const auto& strip = paths[1].message["entities"][0]["lines"][0]["points"];
  EXPECT_NEAR(strip[0]["x"].get<double>(), 0.95, 1e-9);  // joined to second 0's last point
  EXPECT_EQ(strip.size(), 21u);

  const double inf = std::numeric_limits<double>::infinity();
  for (double d : {0.9, 0.8, 0.35, 0.8, 0.9}) live.safety(3.0, 0.1, d, inf);
  const auto safety = capture.on(fg::kSafety);
  ASSERT_EQ(safety.size(), 1u);
  EXPECT_NEAR(safety[0].message["min_agent_distance"].get<double>(), 0.35, 1e-12);  // the dip is kept
  EXPECT_TRUE(safety[0].message["min_obstacle_clearance"].is_null());
  EXPECT_NEAR(safety[0].message["agent_distance_limit"].get<double>(), 0.4, 1e-12);
}

// A WebSocket client that completes the handshake, subscribes to channel 0 and then never reads.
int stalled_client(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  // A small receive buffer, so the kernel holds little and the server's queue fills.
  const int small = 4096;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  const std::string upgrade =
      "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
      "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
  if (write(fd, upgrade.data(), upgrade.size()) != static_cast<ssize_t>(upgrade.size())) return -1;
  std::string response;
  char c;
  while (response.find("\r\n\r\n") == std::string::npos && read(fd, &c, 1) == 1) response += c;
  if (response.rfind("HTTP/1.1 101", 0) != 0) return -1;
  // A masked text frame (clients must mask): the subscription.
  const std::string text = R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":0}]})";
  std::string frame = {'\x81', static_cast<char>(0x80 | text.size())};
  const char mask[4] = {1, 2, 3, 4};
  frame.append(mask, 4);
  for (std::size_t i = 0; i < text.size(); ++i) frame += static_cast<char>(text[i] ^ mask[i % 4]);
  if (write(fd, frame.data(), frame.size()) != static_cast<ssize_t>(frame.size())) return -1;
  return fd;
}

long resident_kib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// 40 MB published to a client that stopped reading: the server queues at most its buffer for it,
// drops the rest, and its memory does not grow with what was published.
TEST(Server, AClientThatStopsReadingLosesMessagesNotTheServersMemory) {
  viz::ServerOptions options;
  options.port = 0;
  options.client_buffer_bytes = 1u << 20;
  viz::Server server(options, {{"/big", "deformguide.Test", "{}"}}, {viz::Keep::None});
  const int fd = stalled_client(server.port());
  ASSERT_GE(fd, 0);
  for (int i = 0; i < 100 && server.stats().clients_now == 0; ++i) usleep(10'000);
  usleep(100'000);  // the subscription is read
  const long before = resident_kib();
  const std::string payload(100'000, 'x');
  for (int i = 0; i < 400; ++i) {
    server.publish(0, static_cast<std::uint64_t>(i), payload);
    usleep(500);
  }
  // Each frame is sent, dropped, or among the at most ten (1 MiB / 100 kB) still queued.
  const std::uint64_t queued_at_most = options.client_buffer_bytes / payload.size();
  for (int i = 0; i < 100 && server.stats().frames_sent + server.stats().frames_dropped + queued_at_most < 400; ++i)
    usleep(10'000);
  const viz::ServerStats s = server.stats();
  EXPECT_GE(s.frames_sent + s.frames_dropped + queued_at_most, 400u);
  EXPECT_GT(s.frames_dropped, 300u);
  EXPECT_LE(s.queued_bytes_max, options.client_buffer_bytes);
  EXPECT_LT(resident_kib() - before, 16 * 1024) << "KiB grown while 40 MB were published";
  close(fd);
}

}  // namespace
