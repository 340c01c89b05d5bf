#include "latency/ping.hpp"

#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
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

int max_points() { return kMaxParts * msg::MAX_CLOUD_POINTS; }

namespace {

using Clock = std::chrono::steady_clock;

dds::NodeOptions node_options(const char* name, bool default_qos) {
  dds::NodeOptions o(name, msg::SENDER_TEST);  // a measuring tool, not a mission service
  o.default_endpoint_qos = default_qos;
  return o;
}

// A cloud of `points` finite points on a 10 m cube (the values do not matter, only the size on the
// wire), split into parts of at most MAX_CLOUD_POINTS; part k is instance (agent) k.
std::vector<msg::PointCloud> make_cloud(int points) {
  std::vector<msg::PointCloud> parts;
  for (int first = 0; first < points; first += msg::MAX_CLOUD_POINTS) {
    msg::PointCloud& m = parts.emplace_back();
    m.agent(static_cast<int>(parts.size()) - 1);
    m.points().resize(static_cast<std::size_t>(std::min(points - first, msg::MAX_CLOUD_POINTS)));
    for (std::size_t j = 0; j < m.points().size(); ++j) {
      const int i = first + static_cast<int>(j);
      m.points()[j].x(static_cast<float>(i % 100) * 0.1f);
      m.points()[j].y(static_cast<float>((i / 100) % 100) * 0.1f);
      m.points()[j].z(static_cast<float>(i / 10000) * 0.1f);
    }
  }
  return parts;
}

// The one ping (all parts of one cloud) in flight. The writer restamps the header of every sample
// it sends, so the echo returns the payload untouched and the ping's number travels in origin.x
// (exact below 2^53), the part's index in agent.
struct Outstanding {
  std::mutex mutex;
  std::condition_variable arrived_cv;
  double seq = 0;
  std::vector<std::size_t> part_points;  // expected size of each part
  std::vector<bool> returned;
  std::size_t missing = 0;  // parts not back yet
  bool arrived = false;     // every part back
  Clock::time_point at;
  int mismatched = 0;
};

}  // namespace

std::optional<PingResult> ping(const PingOptions& options) {
  dds::Participant node(node_options("dg-latency", options.default_qos));
  Outstanding out;
  auto pongs = node.reader(dds::topic::LatencyPong, [&](const msg::PointCloud& m) {
    const auto now = Clock::now();  // first, so the lock and the checks are not counted
    std::lock_guard<std::mutex> lock(out.mutex);
    const auto part = static_cast<std::size_t>(m.agent());
    if (m.origin().x() != out.seq || part >= out.part_points.size() || out.returned[part] ||
        m.points().size() != out.part_points[part]) {
      ++out.mismatched;
      return;
    }
    out.returned[part] = true;
    if (--out.missing > 0) return;
    out.arrived = true;
    out.at = now;
    out.arrived_cv.notify_one();
  });
  auto pings = node.writer(dds::topic::LatencyPing);

  std::optional<EchoPeer> peer;
  if (options.spawn_echo) {
    peer.emplace(std::vector<std::string>{"--echo", "--qos", options.default_qos ? "default" : "tuned", "--log-level",
                                          options.log_level},
                 options.echo_wrapper);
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
    std::vector<msg::PointCloud> cloud = make_cloud(points);
    std::vector<double> one_way_ms;
    int lost = 0;
    int mismatched_before = 0;
    {
      std::lock_guard<std::mutex> lock(out.mutex);
      mismatched_before = out.mismatched;
    }
    for (int k = 0; k < options.warmup + options.samples; ++k) {
      if (!util::running()) return std::nullopt;
      ++seq;
      std::unique_lock<std::mutex> lock(out.mutex);
      out.seq = seq;
      out.part_points.clear();
      for (auto& part : cloud) {
        part.origin().x(seq);
        out.part_points.push_back(part.points().size());
      }
      out.returned.assign(cloud.size(), false);
      out.missing = cloud.size();
      out.arrived = false;
      lock.unlock();
      const auto sent = Clock::now();
      // A best-effort write that is refused never leaves; its timeout below counts it as lost.
      for (auto& part : cloud) pings->write(part);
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
  auto pongs = node.writer(dds::topic::LatencyPong);
  auto pings = node.reader(dds::topic::LatencyPing, [&](const msg::PointCloud& m) {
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
