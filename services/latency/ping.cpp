#include "latency/ping.hpp"

#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <stdexcept>

#include "PointCloud.h"
#include "dds/node.hpp"
#include "latency/peer.hpp"
#include "util/process.hpp"

namespace dg::latency {

namespace {

using Clock = std::chrono::steady_clock;

dds::NodeOptions node_options(const char* name, bool default_qos) {
  dds::NodeOptions o(name, msg::SENDER_TEST);  // a measuring tool, not a mission service
  o.default_endpoint_qos = default_qos;
  return o;
}

// Finite points on a 10 m cube; the values do not matter, only the size on the wire.
msg::PointCloud make_cloud(int points) {
  msg::PointCloud m;
  m.agent(0);
  m.points().resize(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    m.points()[i].x(static_cast<float>(i % 100) * 0.1f);
    m.points()[i].y(static_cast<float>((i / 100) % 100) * 0.1f);
    m.points()[i].z(static_cast<float>(i / 10000) * 0.1f);
  }
  return m;
}

// The one ping in flight. The writer restamps the header of every sample it sends, so the echo
// returns the payload untouched and the ping's number travels in origin.x (exact below 2^53).
struct Outstanding {
  std::mutex mutex;
  std::condition_variable arrived_cv;
  double seq = 0;
  std::size_t points = 0;
  bool arrived = false;
  Clock::time_point at;
  int mismatched = 0;
};

}  // namespace

std::optional<PingResult> ping(const PingOptions& options) {
  dds::Participant node(node_options("dg-latency", options.default_qos));
  Outstanding out;
  auto pongs = node.reader<msg::PointCloud>(dds::Topic::LatencyPong, [&](const msg::PointCloud& m) {
    const auto now = Clock::now();  // first, so the lock and the checks are not counted
    std::lock_guard<std::mutex> lock(out.mutex);
    if (out.arrived || m.origin().x() != out.seq || m.points().size() != out.points) {
      ++out.mismatched;
      return;
    }
    out.arrived = true;
    out.at = now;
    out.arrived_cv.notify_one();
  });
  auto pings = node.writer<msg::PointCloud>(dds::Topic::LatencyPing);

  std::optional<EchoPeer> peer;
  if (options.spawn_echo) {
    peer.emplace(std::vector<std::string>{"--echo", "--qos", options.default_qos ? "default" : "tuned",
                                          "--log-level", options.log_level});
    spdlog::info("echo peer started as a separate process, pid {}", peer->pid());
  }
  const auto check_peer = [&] {
    if (!peer) return;
    const std::string how = peer->exited();
    if (!how.empty()) throw std::runtime_error("the echo peer (dg-latency --echo) ended: " + how);
  };

  const auto discovery_end = Clock::now() + std::chrono::duration<double>(options.discovery_s);
  while (pings->matched_readers() < 1 || pongs->matched_writers() < 1) {
    check_peer();
    if (Clock::now() > discovery_end)
      throw std::runtime_error("no echo peer on domain " + std::to_string(node.domain()) + " (profile " +
                               node.profile() + ") within " + std::to_string(options.discovery_s) +
                               " s; with --external-echo, start `dg-latency --echo` with the same DG_DOMAIN, "
                               "DG_PROFILE and --qos");
    if (!util::sleep_while_running(std::chrono::milliseconds(10))) return std::nullopt;
  }

  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeout_s));
  double seq = 0;
  PingResult result{{}, node.profile()};
  for (int points : options.points) {
    msg::PointCloud cloud = make_cloud(points);
    std::vector<double> one_way_ms;
    int lost = 0;
    int mismatched_before = 0;
    {
      std::lock_guard<std::mutex> lock(out.mutex);
      mismatched_before = out.mismatched;
    }
    for (int k = 0; k < options.warmup + options.samples; ++k) {
      if (!util::running()) return std::nullopt;
      cloud.origin().x(++seq);
      std::unique_lock<std::mutex> lock(out.mutex);
      out.seq = seq;
      out.points = cloud.points().size();
      out.arrived = false;
      lock.unlock();
      const auto sent = Clock::now();
      // A best-effort write that is refused never leaves; its timeout below counts it as lost.
      pings->write(cloud);
      lock.lock();
      const bool arrived = out.arrived_cv.wait_until(lock, sent + timeout, [&] { return out.arrived; });
      const auto at = out.at;
      lock.unlock();
      if (k < options.warmup) continue;
      if (arrived) {
        one_way_ms.push_back(0.5 * std::chrono::duration<double, std::milli>(at - sent).count());
      } else {
        ++lost;
        check_peer();
      }
    }
    std::lock_guard<std::mutex> lock(out.mutex);
    result.rows.push_back(summarize(points, std::move(one_way_ms), lost, out.mismatched - mismatched_before));
  }
  if (pongs->dropped() > 0) spdlog::warn("{} invalid pongs dropped", pongs->dropped());
  return result;
}

int echo(bool default_qos, int parent_pid) {
  // Dies with the pinger even if that is killed with SIGKILL and cannot stop it.
  if (parent_pid > 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent_pid) return 0;  // the parent ended before prctl took effect
  }
  dds::Participant node(node_options("dg-latency-echo", default_qos));
  auto pongs = node.writer<msg::PointCloud>(dds::Topic::LatencyPong);
  auto pings = node.reader<msg::PointCloud>(dds::Topic::LatencyPing, [&](const msg::PointCloud& m) {
    msg::PointCloud copy = m;
    pongs->write(copy);
  });
  spdlog::info("echoing dg/latency/ping to dg/latency/pong (domain {}, profile {}, {} QoS)", node.domain(),
               node.profile(), default_qos ? "Fast DDS default" : "tuned");
  while (util::sleep_while_running(std::chrono::milliseconds(100))) {
  }
  spdlog::info("{} pings echoed", pings->accepted());
  return 0;
}

}  // namespace dg::latency
