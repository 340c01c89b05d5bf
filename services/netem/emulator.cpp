#include "emulator.hpp"

#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <vector>

#include "util/process.hpp"

namespace dg::netem {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::string> rule(const char* action, const std::string& dev, int queue) {
  return {
      "iptables",      "-w", "5", action, "OUTPUT", "-o", dev, "-j", "NFQUEUE", "--queue-num", std::to_string(queue),
      "--queue-bypass"};
}

struct Held {
  std::uint32_t id;
  std::int64_t release_ns;
};

// What the link did over one report period. A stall in a run then tells its cause: the rate's queue
// building up (long holds), this emulator running late on loaded cores (late releases), or our
// socket overflowing (overruns: the kernel dropped packets the profile did not).
struct Period {
  static constexpr std::int64_t kLengthNs = 5'000'000'000;
  std::int64_t start_ns = 0;
  std::uint64_t packets = 0, bytes = 0, dropped = 0, overruns = 0;
  std::int64_t longest_hold_ns = 0;  // release time - offer time: delay, jitter and the rate's queue
  std::int64_t latest_ns = 0;        // how long after its release time a packet was let go
  std::size_t most_held = 0;
};

struct Queue {
  explicit Queue(Link l) : link(std::move(l)) {}
  Link link;
  nfq_q_handle* handle = nullptr;
  std::deque<Held> held;  // in release order: the link never reorders
  bool stopping = false;  // accept whatever still arrives
  std::uint64_t passed = 0, dropped = 0;
  Period period;

  void verdict(std::uint32_t id, bool accept) {
    nfq_set_verdict(handle, id, accept ? NF_ACCEPT : NF_DROP, 0, nullptr);
    ++(accept ? passed : dropped);
  }
  void release_due(std::int64_t now) {
    while (!held.empty() && held.front().release_ns <= now) {
      period.latest_ns = std::max(period.latest_ns, now - held.front().release_ns);
      verdict(held.front().id, true);
      held.pop_front();
    }
  }
  // One line per period; a warning when a packet waited far longer than the profile's worst delay.
  void report(std::int64_t now) {
    if (now - period.start_ns < Period::kLengthNs) return;
    const LinkProfile& p = link.profile();
    const double s = 1e-9 * static_cast<double>(now - period.start_ns);
    const double hold_ms = 1e-6 * static_cast<double>(period.longest_hold_ns),
                 late_ms = 1e-6 * static_cast<double>(period.latest_ns);
    const bool stalled = hold_ms > p.delay_ms + p.jitter_ms + 100 || late_ms > 50 || period.overruns > 0;
    spdlog::log(
        stalled ? spdlog::level::warn : spdlog::level::info,
        "last {:.1f} s: {} packets, {:.2f} Mbit/s, {} dropped, longest hold {:.1f} ms, released up to {:.1f} ms "
        "late, at most {} held, {} socket overruns",
        s, period.packets, 8e-6 * static_cast<double>(period.bytes) / s, period.dropped, hold_ms, late_ms,
        period.most_held, period.overruns);
    period = Period{now};
  }
};

int on_packet(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void* data) {
  auto& q = *static_cast<Queue*>(data);
  const std::uint32_t id = ntohl(nfq_get_msg_packet_hdr(nfa)->packet_id);
  if (q.stopping) {
    q.verdict(id, true);
    return 0;
  }
  // Only the IPv4 header is copied to us; its total length is the packet's size on the wire.
  unsigned char* payload = nullptr;
  const int copied = nfq_get_payload(nfa, &payload);
  std::size_t bytes = copied > 0 ? static_cast<std::size_t>(copied) : 0;
  if (copied >= 4) bytes = (static_cast<std::size_t>(payload[2]) << 8) | payload[3];
  const std::int64_t now = now_ns();
  const auto v = q.link.offer(now, bytes);
  ++q.period.packets;
  q.period.bytes += bytes;
  if (v.drop) {
    q.verdict(id, false);  // at once: holding a lost packet would only fill the kernel's queue
    ++q.period.dropped;
  } else {
    q.held.push_back({id, v.release_ns});
    q.period.longest_hold_ns = std::max(q.period.longest_hold_ns, v.release_ns - now);
    q.period.most_held = std::max(q.period.most_held, q.held.size());
  }
  return 0;
}

// Hands every message waiting on the socket to on_packet; false on a socket error.
bool drain(nfq_handle* h, int fd, std::vector<char>& buf, Queue& q) {
  for (;;) {
    const ssize_t n = recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
    if (n > 0) {
      nfq_handle_packet(h, buf.data(), static_cast<int>(n));
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return true;
    if (n < 0 && errno == ENOBUFS) {
      // The kernel could not hand us a packet (our socket buffer was full) and dropped it: a loss
      // the profile did not ask for, reported with the period.
      ++q.period.overruns;
      continue;
    }
    spdlog::error("reading the queue: {}", n == 0 ? "closed" : std::strerror(errno));
    return false;
  }
}

}  // namespace

bool tc_available(const std::string& dev, const LinkProfile& p) {
  std::vector<std::string> args{"tc",
                                "qdisc",
                                "add",
                                "dev",
                                dev,
                                "root",
                                "netem",
                                "delay",
                                num(p.delay_ms) + "ms",
                                num(p.jitter_ms) + "ms",
                                "loss",
                                num(p.loss * 100) + "%"};
  if (p.rate_mbit > 0) args.insert(args.end(), {"rate", num(p.rate_mbit) + "mbit"});
  return util::run_command(args) == 0;
}

int run_tc(const std::string& dev) {
  std::printf("ready\n");
  std::fflush(stdout);
  while (util::sleep_while_running(std::chrono::milliseconds(100))) {
  }
  if (util::run_command({"tc", "qdisc", "del", "dev", dev, "root"}) != 0) {
    spdlog::error("cannot remove the netem qdisc of {}", dev);
    return 1;
  }
  return 0;
}

int run_nfqueue(const std::string& dev, int queue, Link link) {
  Queue q(std::move(link));
  nfq_handle* h = nfq_open();
  if (!h) throw std::runtime_error(std::string("cannot open netfilter queue netlink: ") + std::strerror(errno));
  q.handle = nfq_create_queue(h, static_cast<std::uint16_t>(queue), &on_packet, &q);
  if (!q.handle) {
    nfq_close(h);
    throw std::runtime_error("cannot bind NFQUEUE " + std::to_string(queue) + " (another emulator on it?)");
  }
  nfq_set_mode(q.handle, NFQNL_COPY_PACKET, 4);
  // Held packets count against the kernel's queue; netem's default limit is 1000, ours is roomier so
  // a second of 50 Mbit/s traffic fits.
  nfq_set_queue_maxlen(q.handle, 10000);
  const int fd = nfq_fd(h);
  const int rcvbuf = 8 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf);

  // Listening before the rule exists, so no packet meets an empty queue.
  if (util::run_command(rule("-I", dev, queue)) != 0) {
    nfq_destroy_queue(q.handle);
    nfq_close(h);
    throw std::runtime_error("iptables could not add the NFQUEUE rule on " + dev + " (is iptables installed?)");
  }
  std::printf("ready\n");
  std::fflush(stdout);

  std::vector<char> buf(1 << 16);
  bool ok = true;
  q.period.start_ns = now_ns();
  while (ok && util::running()) {
    const std::int64_t now = now_ns();
    q.release_due(now);
    q.report(now);
    std::int64_t wait = 100'000'000;  // wake up now and then to notice a stop
    if (!q.held.empty()) wait = std::min(wait, q.held.front().release_ns - now);
    const timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
    pollfd p{fd, POLLIN, 0};
    if (ppoll(&p, 1, &ts, nullptr) > 0) ok = drain(h, fd, buf, q);
  }

  // Packets in flight at the stop are delivered, not lost: no new ones are queued once the rule is
  // gone, then those already queued or held are accepted.
  const bool removed = util::run_command(rule("-D", dev, queue)) == 0;
  q.stopping = true;
  drain(h, fd, buf, q);
  for (const auto& held : q.held) q.verdict(held.id, true);
  q.held.clear();
  nfq_destroy_queue(q.handle);
  nfq_close(h);
  spdlog::info("{} packets passed, {} dropped", q.passed, q.dropped);
  if (!removed) spdlog::error("cannot remove the NFQUEUE rule on {}", dev);
  return ok && removed ? 0 : 1;
}

}  // namespace dg::netem
