#include "viz/server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "util/clock.hpp"

namespace dg::viz {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::size_t kLatencyWindow = 1u << 17;  // the latest frames' latencies, for the percentiles
constexpr std::size_t kKeptEvents = 10000;        // Keep::All: more events than any mission has

void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

// A binary Message Data frame: opcode 1, subscription id, timestamp, payload (little endian).
std::string message_frame(std::uint32_t subscription, std::uint64_t t_ns, const std::string& payload) {
  std::string f;
  f.reserve(13 + payload.size());
  f += '\x01';
  put_le(f, subscription, 4);
  put_le(f, t_ns, 8);
  return f += payload;
}

std::string time_frame(std::uint64_t t_ns) {
  std::string f(1, '\x02');
  put_le(f, t_ns, 8);
  return f;
}

bool offers_subprotocol(beast::string_view header) {
  std::string list(header);
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    std::string item = list.substr(start, end - start);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item == kSubprotocol) return true;
    start = end + 1;
  }
  return false;
}

// A client message that breaks the protocol: the client is closed with this reason.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::uint32_t id_field(const json& j, const char* key, const char* where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_integer() || it->get<std::int64_t>() < 0 ||
      it->get<std::int64_t>() > std::int64_t{0xffffffff})
    throw BadInput(std::string(where) + ": '" + key + "' must be an integer in 0..2^32-1");
  return it->get<std::uint32_t>();
}

const json& array_field(const json& j, const char* key, const char* where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array()) throw BadInput(std::string(where) + ": '" + key + "' must be an array");
  return *it;
}

}  // namespace

struct Session;

struct Server::Impl {
  ServerOptions options;
  std::vector<report::foxglove::Channel> channels;
  std::vector<Keep> keep;
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::atomic<bool> stopping{false};
  // The io thread's alone.
  std::vector<std::shared_ptr<Session>> sessions;   // open WebSockets
  std::vector<std::weak_ptr<Session>> connections;  // every connection, the HTTP ones too, for the shutdown
  asio::steady_timer deadline{ioc};
  std::size_t closing = 0;  // WebSockets whose close handshake the shutdown waits for
  std::vector<std::deque<std::pair<std::uint64_t, std::shared_ptr<const std::string>>>> kept;

  mutable std::mutex stats_mutex;
  ServerStats stats;
  std::vector<double> latencies_ms;  // ring of kLatencyWindow
  std::size_t latency_next = 0;

  void accept();
  void remove(const Session* s);
  void shut_down();
  void latency(double ms) {
    std::lock_guard<std::mutex> lock(stats_mutex);
    if (latencies_ms.size() < kLatencyWindow)
      latencies_ms.push_back(ms);
    else
      latencies_ms[latency_next++ % kLatencyWindow] = ms;
    ++stats.latency_samples;
  }
  template <class F>
  void count(F&& f) {
    std::lock_guard<std::mutex> lock(stats_mutex);
    f(stats);
  }
};

struct Session : std::enable_shared_from_this<Session> {
  struct Out {
    std::string data;
    bool text = false;
    bool message = false;        // a Message Data frame (counted as sent)
    std::int64_t origin_ns = 0;  // wall ns, for the latency
  };

  Session(tcp::socket socket, Server::Impl& server) : ws(std::move(socket)), server(server) {}

  websocket::stream<beast::tcp_stream> ws;
  Server::Impl& server;
  beast::flat_buffer buffer;
  http::request<http::string_body> request;
  http::response<http::string_body> response;
  std::map<std::uint32_t, std::size_t> subscriptions;  // id -> channel
  std::deque<Out> queue;
  std::size_t queued_bytes = 0, peak_bytes = 0;
  bool writing = false, open = false, closing = false;

  void start() {
    beast::get_lowest_layer(ws).expires_after(std::chrono::seconds(10));
    http::async_read(ws.next_layer(), buffer, request,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  void on_request(beast::error_code ec) {
    if (ec) return;
    if (!websocket::is_upgrade(request)) return reply_http();
    if (!offers_subprotocol(request[http::field::sec_websocket_protocol]))
      return reply_http(http::status::bad_request,
                        std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol + " only\n");
    if (server.sessions.size() >= server.options.max_clients)
      return reply_http(http::status::service_unavailable, "too many clients\n");
    beast::get_lowest_layer(ws).expires_never();
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "dg-viz");
    }));
    ws.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void reply_http(http::status status = http::status::ok, std::string body = {}) {
    const bool page = status == http::status::ok && request.method() == http::verb::get &&
                      (request.target() == "/" || request.target() == "/index.html") && !server.options.page.empty();
    if (status == http::status::ok && !page) status = http::status::not_found, body = "not found\n";
    response = http::response<http::string_body>(status, request.version());
    response.set(http::field::server, "dg-viz");
    response.set(http::field::content_type, page ? "text/html; charset=utf-8" : "text/plain");
    response.body() = page ? server.options.page : std::move(body);
    response.keep_alive(false);
    response.prepare_payload();
    http::async_write(ws.next_layer(), response, [self = shared_from_this()](beast::error_code, std::size_t) {
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws).socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  void on_accept(beast::error_code ec) {
    if (ec) return;
    open = true;
    server.sessions.push_back(shared_from_this());
    server.count([](ServerStats& s) { ++s.clients_total, ++s.clients_now; });
    buffer.clear();
    send_text({{"op", "serverInfo"},
               {"name", "dg-viz"},
               {"capabilities", {"time"}},
               {"metadata", json::object()},
               {"sessionId", std::to_string(util::MissionClock::wall_ns())}});
    json channels = json::array();
    for (std::size_t i = 0; i < server.channels.size(); ++i) {
      const auto& c = server.channels[i];
      channels.push_back({{"id", i},
                          {"topic", c.topic},
                          {"encoding", "json"},
                          {"schemaName", c.schema_name},
                          {"schema", c.schema},
                          {"schemaEncoding", "jsonschema"}});
    }
    send_text({{"op", "advertise"}, {"channels", channels}});
    read();
  }

  void read() {
    ws.async_read(buffer, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return fail();
    try {
      if (!ws.got_text()) throw BadInput("binary client messages are not accepted (no clientPublish)");
      handle(beast::buffers_to_string(buffer.data()));
    } catch (const BadInput& e) {
      return close_bad(e.what());
    }
    buffer.consume(buffer.size());
    if (!closing) read();
  }

  void handle(const std::string& text) {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) throw BadInput("a client message must be JSON");
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string())
      throw BadInput("a client message must be a JSON object with a string 'op'");
    const std::string op = j["op"];
    if (op == "subscribe") {
      for (const auto& s : array_field(j, "subscriptions", "subscribe")) {
        if (!s.is_object()) throw BadInput("subscribe: each subscription must be an object");
        const std::uint32_t id = id_field(s, "id", "subscribe");
        const std::uint32_t channel = id_field(s, "channelId", "subscribe");
        if (channel >= server.channels.size())
          status(2, "subscribe: no channel " + std::to_string(channel));
        else if (subscriptions.count(id))
          status(2, "subscribe: subscription id " + std::to_string(id) + " is in use");
        else {
          subscriptions[id] = channel;
          for (const auto& [t_ns, payload] : server.kept[channel]) send_message(id, t_ns, *payload, 0);
        }
      }
    } else if (op == "unsubscribe") {
      for (const auto& id : array_field(j, "subscriptionIds", "unsubscribe")) {
        if (!id.is_number_integer()) throw BadInput("unsubscribe: 'subscriptionIds' must hold integers");
        if (!subscriptions.erase(id.get<std::uint32_t>()))
          status(1, "unsubscribe: no subscription " + std::to_string(id.get<std::int64_t>()));
      }
    } else {
      status(2, "unsupported op '" + op + "'");
    }
  }

  void status(int level, const std::string& message) {
    send_text({{"op", "status"}, {"level", level}, {"message", message}});
  }

  void send_text(const json& j) { push({j.dump(), true, false, 0}); }

  void send_message(std::uint32_t subscription, std::uint64_t t_ns, const std::string& payload,
                    std::int64_t origin_ns) {
    const std::size_t size = payload.size() + 13;
    if (queued_bytes + size > server.options.client_buffer_bytes) {
      server.count([](ServerStats& s) { ++s.frames_dropped; });
      return;
    }
    push({message_frame(subscription, t_ns, payload), false, true, origin_ns});
  }

  void send_time(std::uint64_t t_ns) {
    if (queued_bytes + 9 <= server.options.client_buffer_bytes) push({time_frame(t_ns), false, false, 0});
  }

  void publish(std::size_t channel, std::uint64_t t_ns, const std::string& payload, std::int64_t origin_ns) {
    for (const auto& [id, c] : subscriptions)
      if (c == channel) send_message(id, t_ns, payload, origin_ns);
  }

  void push(Out out) {
    if (closing) return;
    queued_bytes += out.data.size();
    // The statistics' lock only when this client's queue is fuller than it has been.
    if (queued_bytes > peak_bytes) {
      peak_bytes = queued_bytes;
      server.count([&](ServerStats& s) { s.queued_bytes_max = std::max(s.queued_bytes_max, peak_bytes); });
    }
    queue.push_back(std::move(out));
    if (!writing) write();
  }

  void write() {
    writing = true;
    ws.text(queue.front().text);
    ws.async_write(asio::buffer(queue.front().data),
                   [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_write(ec); });
  }

  void on_write(beast::error_code ec) {
    if (ec) return fail();
    const Out& done = queue.front();
    if (done.origin_ns) server.latency(1e-6 * static_cast<double>(util::MissionClock::wall_ns() - done.origin_ns));
    if (done.message) server.count([](ServerStats& s) { ++s.frames_sent; });
    queued_bytes -= done.data.size();
    queue.pop_front();
    writing = false;
    if (!queue.empty() && !closing) write();
  }

  void close_bad(const std::string& reason) {
    spdlog::warn("dg-viz: closing client {}: {}", endpoint(), reason);
    server.count([](ServerStats& s) { ++s.clients_closed_for_bad_input; });
    closing = true;
    // The frame being written stays until its write ends.
    queue.erase(queue.begin() + (writing ? 1 : 0), queue.end());
    queued_bytes = writing ? queue.front().data.size() : 0;
    // A close reason is at most 123 bytes.
    ws.async_close(websocket::close_reason(websocket::close_code::policy_error, reason.substr(0, 123)),
                   [self = shared_from_this()](beast::error_code) { self->fail(); });
  }

  std::string endpoint() {
    beast::error_code ec;
    const auto e = beast::get_lowest_layer(ws).socket().remote_endpoint(ec);
    return ec ? "?" : e.address().to_string() + ":" + std::to_string(e.port());
  }

  // The server stops: a WebSocket is closed with "going away", a connection still in HTTP is cut.
  void shut_down() {
    if (!open || closing) {
      beast::error_code ignored;
      beast::get_lowest_layer(ws).socket().close(ignored);
      return;
    }
    closing = true;
    ++server.closing;
    queue.erase(queue.begin() + (writing ? 1 : 0), queue.end());
    ws.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {
      if (--self->server.closing == 0) self->server.deadline.cancel();
    });
  }

  void fail() {
    if (!open) return;
    open = false;
    closing = true;
    server.remove(this);
  }
};

void Server::Impl::accept() {
  acceptor.async_accept(ioc, [this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // closed: the server stops
    auto session = std::make_shared<Session>(std::move(socket), *this);
    connections.erase(std::remove_if(connections.begin(), connections.end(), [](const auto& w) { return w.expired(); }),
                      connections.end());
    connections.push_back(session);
    session->start();
    accept();
  });
}

void Server::Impl::shut_down() {
  beast::error_code ignored;
  acceptor.close(ignored);
  for (const auto& w : connections)
    if (auto s = w.lock()) s->shut_down();
  sessions.clear();
  // A client that does not answer the close within a second is cut off.
  if (closing == 0) return;
  deadline.expires_after(std::chrono::seconds(1));
  deadline.async_wait([this](beast::error_code ec) {
    if (ec) return;  // every close answered
    beast::error_code ignored;
    for (const auto& w : connections)
      if (auto s = w.lock()) beast::get_lowest_layer(s->ws).socket().close(ignored);
  });
}

void Server::Impl::remove(const Session* s) {
  sessions.erase(std::remove_if(sessions.begin(), sessions.end(), [&](const auto& p) { return p.get() == s; }),
                 sessions.end());
  count([](ServerStats& st) { --st.clients_now; });
}

Server::Server(ServerOptions options, std::vector<report::foxglove::Channel> channels, std::vector<Keep> keep)
    : impl_(std::make_unique<Impl>()) {
  if (keep.size() != channels.size()) throw std::invalid_argument("viz::Server: one Keep per channel");
  impl_->options = std::move(options);
  impl_->channels = std::move(channels);
  impl_->keep = std::move(keep);
  impl_->kept.resize(impl_->channels.size());
  const std::string where = impl_->options.bind + ":" + std::to_string(impl_->options.port);
  try {
    const tcp::endpoint endpoint(asio::ip::make_address(impl_->options.bind),
                                 static_cast<unsigned short>(impl_->options.port));
    impl_->acceptor.open(endpoint.protocol());
    impl_->acceptor.set_option(asio::socket_base::reuse_address(true));
    impl_->acceptor.bind(endpoint);
    impl_->acceptor.listen();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot listen at " + where + ": " + e.what());
  }
  impl_->accept();
  impl_->thread = std::thread([impl = impl_.get()] { impl->ioc.run(); });
}

Server::~Server() {
  impl_->stopping = true;
  // With the acceptor closed and every connection closed or cut, run() returns by itself, every
  // handler (and the sessions they hold) gone.
  asio::post(impl_->ioc, [impl = impl_.get()] { impl->shut_down(); });
  impl_->thread.join();
}

int Server::port() const { return impl_->acceptor.local_endpoint().port(); }

void Server::publish(std::size_t channel, std::uint64_t t_ns, std::string json, std::int64_t origin_wall_ns) {
  if (impl_->stopping || channel >= impl_->channels.size()) return;
  auto payload = std::make_shared<const std::string>(std::move(json));
  asio::post(impl_->ioc, [impl = impl_.get(), channel, t_ns, payload, origin_wall_ns] {
    auto& kept = impl->kept[channel];
    if (impl->keep[channel] == Keep::Last) kept.clear();
    if (impl->keep[channel] != Keep::None) {
      kept.emplace_back(t_ns, payload);
      if (kept.size() > kKeptEvents) kept.pop_front();
    }
    for (auto& s : impl->sessions) s->publish(channel, t_ns, *payload, origin_wall_ns);
  });
}

void Server::time(std::uint64_t t_ns) {
  if (impl_->stopping) return;
  asio::post(impl_->ioc, [impl = impl_.get(), t_ns] {
    for (auto& s : impl->sessions) s->send_time(t_ns);
  });
}

ServerStats Server::stats() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex);
  ServerStats s = impl_->stats;
  if (!impl_->latencies_ms.empty()) {
    std::vector<double> v = impl_->latencies_ms;
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))]; };
    s.latency_p50_ms = at(0.5), s.latency_p99_ms = at(0.99), s.latency_max_ms = v.back();
  }
  return s;
}

}  // namespace dg::viz
