#pragma once
// A Foxglove WebSocket server (protocol foxglove.websocket.v1) for dg-viz: on connect a client gets
// serverInfo and one advertise of every channel; it subscribes and unsubscribes by channel, and
// receives binary Message Data frames (opcode 1, subscription id, timestamp, JSON payload) and Time
// frames (opcode 2). The same port answers plain HTTP: GET / returns `page` (the live viewer).
//
// Back-pressure: each client has a send queue of at most `client_buffer_bytes`; a frame that does
// not fit is dropped and counted, so a client that stops reading loses messages and the server's
// memory stays within clients x client_buffer_bytes (plus the kernel's socket buffers).
// A malformed client message closes that client with the reason (policy violation); the server and
// the other clients go on. Boost.Beast stays behind this header.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "report/foxglove.hpp"

namespace dg::viz {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8765;  // 0: any free port (tests), see Server::port()
  std::size_t client_buffer_bytes = 4u << 20;
  std::size_t max_clients = 16;
  std::string page;  // HTML at GET /; empty: 404
};

// What a newly subscribed client gets of a channel's past: nothing, the last message (the world, the
// map) or every message (the events, which are few).
enum class Keep { None, Last, All };

struct ServerStats {
  std::uint64_t clients_total = 0, clients_now = 0;
  std::uint64_t frames_sent = 0, frames_dropped = 0;  // Message Data frames, all clients
  std::uint64_t clients_closed_for_bad_input = 0;
  std::size_t queued_bytes_max = 0;  // the fullest any client's queue has been
  // Wall time from a message's origin (Server::publish) to its frame written to the socket, over
  // the frames that carried an origin: milliseconds, -1 when there were none.
  double latency_p50_ms = -1, latency_p99_ms = -1, latency_max_ms = -1;
  std::uint64_t latency_samples = 0;
};

class Server {
 public:
  // Listens at once; throws std::runtime_error naming the address when it cannot.
  Server(ServerOptions options, std::vector<report::foxglove::Channel> channels, std::vector<Keep> keep);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  // Thread-safe. To every client subscribed to `channel` (its index in the constructor's list).
  // origin_wall_ns: when what the message shows was received (util::MissionClock::wall_ns), for
  // the latency statistics; 0 if it has none.
  void publish(std::size_t channel, std::uint64_t t_ns, std::string json, std::int64_t origin_wall_ns = 0);
  // Thread-safe. A Time frame to every client.
  void time(std::uint64_t t_ns);
  ServerStats stats() const;

  struct Impl;  // server.cpp's

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dg::viz
