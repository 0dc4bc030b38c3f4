#include "viewer/server.hpp"

#include "dds/stamp.hpp"
#include "viewer/asset_path.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <array>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace kite::viewer {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// ---- Hub -------------------------------------------------------------------------------

Hub::Hub(size_t capacity) : pending_(capacity), draining_(capacity) {}

void Hub::push(uint16_t topic, const replay::SampleView& v) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++pushed_;
  if (n_pending_ == pending_.size()) {
    ++dropped_;  // the server thread is behind by the whole capacity: drop, never wait
    return;
  }
  Item& it = pending_[n_pending_++];
  it.topic = topic;
  it.stamp_ns = v.stamp_ns != 0 ? v.stamp_ns : v.reception_ns;
  it.data.assign(reinterpret_cast<const char*>(v.data), v.size);
}

uint64_t Hub::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}
uint64_t Hub::pushed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pushed_;
}

// ---- Server internals -------------------------------------------------------------------

namespace {

uint64_t steady_ns() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::steady_clock::now().time_since_epoch())
                                   .count());
}

class WsSession;

}  // namespace

struct Server::Impl {
  Impl(const ViewerSettings& s, std::string www, std::vector<TopicChannels> t,
       std::shared_ptr<spdlog::logger> l)
      : settings(s),
        www_dir(std::move(www)),
        topics(std::move(t)),
        log(std::move(l)),
        hub(4096),
        acceptor(ioc),
        tick(ioc),
        latched_cdr(topics.size()),
        latched_json(topics.size()),
        latched_stamp_ns(topics.size(), 0),
        last_json_ns(topics.size(), 0) {
    for (const auto& tc : topics) {
      channels.push_back(tc.cdr);
      channels.push_back(tc.json);
    }
    advertise = std::make_shared<const std::string>(advertise_json(channels));
    session_id = std::to_string(dds::now_ns());
  }

  void do_accept();
  void on_tick();
  void fan_out(const Hub::Item& item, uint64_t now);
  // channel id -> (topic index, json?) ; false if unknown.
  bool find_channel(uint32_t id, size_t* topic, bool* json) const {
    for (size_t i = 0; i < topics.size(); ++i) {
      if (topics[i].cdr.id == id) {
        *topic = i;
        *json = false;
        return true;
      }
      if (topics[i].json.id == id) {
        *topic = i;
        *json = true;
        return true;
      }
    }
    return false;
  }

  ViewerSettings settings;
  std::string www_dir;
  std::vector<TopicChannels> topics;
  std::vector<Channel> channels;
  std::shared_ptr<const std::string> advertise;
  std::string session_id;
  std::shared_ptr<spdlog::logger> log;
  Hub hub;
  net::io_context ioc{1};
  tcp::acceptor acceptor;
  net::steady_timer tick;
  std::vector<std::shared_ptr<WsSession>> sessions;
  int pending_upgrades = 0;
  // Last samples of the config topics (and the last few health reports), sent to a new
  // subscriber: the latched values of a late joiner.
  std::vector<std::shared_ptr<const std::string>> latched_cdr, latched_json;
  std::vector<uint64_t> latched_stamp_ns;
  std::vector<uint64_t> last_json_ns;
  std::deque<std::pair<uint64_t, std::shared_ptr<const std::string>>> health_cdr, health_json;
  ServerStats stats;
  uint64_t next_client = 1;
  bool stopped = false;
};

namespace {

// ---- WebSocket session ------------------------------------------------------------------

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  static constexpr int kSendBuffer = 256 * 1024;  // [bytes] SO_SNDBUF of a WebSocket client

  WsSession(Server::Impl& srv, tcp::socket&& socket, uint64_t id)
      : srv_(srv),
        ws_(std::move(socket)),
        queue_(static_cast<size_t>(srv.settings.queue_messages),
               static_cast<size_t>(srv.settings.queue_bytes)),
        id_(id) {}

  void run(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    // A fixed kernel send buffer (no autotuning to megabytes): a client that stops reading
    // backs up into its ClientQueue within seconds, where it is decimated and detected.
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().set_option(
        net::socket_base::send_buffer_size(kSendBuffer), ec);
    websocket::stream_base::timeout t{};
    t.handshake_timeout = std::chrono::seconds(10);
    t.idle_timeout = websocket::stream_base::none();
    t.keep_alive_pings = false;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "kite-viewer");
    }));
    ws_.read_message_max(static_cast<size_t>(srv_.settings.max_request_bytes));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  bool closed() const { return closed_; }
  bool open() const { return accepted_ && !closed_; }
  uint64_t id() const { return id_; }
  const ClientQueue& queue() const { return queue_; }

  // Subscription id of this client for channel `channel_id`, or -1.
  int64_t subscription_of(uint32_t channel_id) const {
    auto it = by_channel_.find(channel_id);
    return it == by_channel_.end() ? -1 : static_cast<int64_t>(it->second);
  }

  void send_sample(uint32_t sub_id, uint64_t stamp_ns, std::shared_ptr<const std::string> payload,
                   bool droppable) {
    Outgoing m;
    m.payload = std::move(payload);
    m.binary = true;
    m.droppable = droppable;
    write_message_data_prefix(sub_id, stamp_ns, m.prefix);
    enqueue(std::move(m));
  }

  void send_text(std::shared_ptr<const std::string> text) {
    Outgoing m;
    m.payload = std::move(text);
    enqueue(std::move(m));
  }

  void status(StatusLevel level, const std::string& message) {
    send_text(std::make_shared<const std::string>(status_json(level, message)));
  }

  void check_stall(uint64_t now) {
    if (closed_) return;
    const auto timeout = static_cast<uint64_t>(srv_.settings.stall_timeout_s * 1e9);
    if (queue_.stalled(now, timeout)) {
      ++srv_.stats.clients_closed_stalled;
      close("stalled: a write pending for more than " +
            std::to_string(srv_.settings.stall_timeout_s) + " s");
    }
  }

  void close(const std::string& why) {
    if (closed_) return;
    closed_ = true;
    srv_.log->info("client {} closed: {} (sent {}, dropped {})", id_, why, sent_, queue_.dropped());
    srv_.stats.messages_dropped += queue_.dropped();
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  void on_accept(beast::error_code ec) {
    --srv_.pending_upgrades;
    if (ec) {
      close("handshake failed: " + ec.message());
      return;
    }
    accepted_ = true;
    srv_.sessions.push_back(shared_from_this());
    srv_.log->info("client {} connected ({} open)", id_, srv_.sessions.size());
    send_text(std::make_shared<const std::string>(server_info_json(
        "kite-viewer " + std::string("(kite guidance ground station)"), srv_.session_id)));
    send_text(srv_.advertise);
    do_read();
  }

  void do_read() {
    ws_.async_read(
        buffer_, [self = shared_from_this()](beast::error_code ec, size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (closed_) return;
    if (ec) {
      // message_too_big: Beast has sent close 1009; protocol errors: 1002.
      close(ec == websocket::error::closed ? "closed by the client" : "read: " + ec.message());
      return;
    }
    if (!ws_.got_text()) {
      status(StatusLevel::kError,
             "binary client messages are not supported (no clientPublish capability)");
    } else {
      handle_text(beast::buffers_to_string(buffer_.data()));
    }
    buffer_.consume(buffer_.size());
    do_read();
  }

  void handle_text(const std::string& text) {
    ClientRequest req;
    const std::string err = parse_client_text(text, &req);
    if (!err.empty()) {
      status(StatusLevel::kError, err);
      return;
    }
    if (req.op == ClientRequest::Op::kUnsubscribe) {
      for (uint32_t id : req.unsubscribe_ids) {
        auto it = subs_.find(id);
        if (it == subs_.end()) {
          status(StatusLevel::kWarning,
                 "unsubscribe: unknown subscription id " + std::to_string(id));
          continue;
        }
        by_channel_.erase(it->second);
        subs_.erase(it);
      }
      return;
    }
    for (const auto& s : req.subscriptions) {
      size_t topic = 0;
      bool json = false;
      if (!srv_.find_channel(s.channel_id, &topic, &json)) {
        status(StatusLevel::kError,
               "subscribe: unknown channel id " + std::to_string(s.channel_id));
        continue;
      }
      if (subs_.count(s.id) != 0) {
        status(StatusLevel::kError,
               "subscribe: subscription id " + std::to_string(s.id) + " is already in use");
        continue;
      }
      if (by_channel_.count(s.channel_id) != 0) {
        status(StatusLevel::kError,
               "subscribe: channel " + std::to_string(s.channel_id) + " is already subscribed");
        continue;
      }
      subs_[s.id] = s.channel_id;
      by_channel_[s.channel_id] = s.id;
      // The latched values of a late joiner.
      const auto& latched = json ? srv_.latched_json[topic] : srv_.latched_cdr[topic];
      if (latched) send_sample(s.id, latched_stamp(topic, json), latched, false);
      if (srv_.topics[topic].cdr.topic == "system/health") {
        for (const auto& [stamp, p] : json ? srv_.health_json : srv_.health_cdr) {
          send_sample(s.id, stamp, p, false);
        }
      }
    }
  }

  uint64_t latched_stamp(size_t topic, bool json) const;

  void enqueue(Outgoing m) {
    if (closed_) return;
    if (queue_.push(std::move(m)) == ClientQueue::Push::kOverflow) {
      ++srv_.stats.clients_closed_overflow;
      close("send queue overflow of undroppable messages");
      return;
    }
    if (!writing_) do_write();
  }

  void do_write() {
    if (queue_.empty() || closed_) {
      writing_ = false;
      return;
    }
    writing_ = true;
    in_flight_ = queue_.pop();
    queue_.write_started(steady_ns());
    auto handler = [self = shared_from_this()](beast::error_code ec, size_t) {
      self->on_write(ec);
    };
    if (in_flight_.binary) {
      ws_.binary(true);
      std::array<net::const_buffer, 2> bufs{
          net::const_buffer(in_flight_.prefix, kMessageDataPrefixSize),
          net::const_buffer(in_flight_.payload->data(), in_flight_.payload->size())};
      ws_.async_write(bufs, std::move(handler));
    } else {
      ws_.text(true);
      ws_.async_write(net::const_buffer(in_flight_.payload->data(), in_flight_.payload->size()),
                      std::move(handler));
    }
  }

  void on_write(beast::error_code ec) {
    queue_.write_done();
    in_flight_ = Outgoing{};
    if (ec) {
      close("write: " + ec.message());
      return;
    }
    ++sent_;
    ++srv_.stats.messages_sent;
    do_write();
  }

  Server::Impl& srv_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  ClientQueue queue_;
  Outgoing in_flight_;
  std::map<uint32_t, uint32_t> subs_;        // subscription id -> channel id
  std::map<uint32_t, uint32_t> by_channel_;  // channel id -> subscription id
  uint64_t id_;
  uint64_t sent_ = 0;
  bool accepted_ = false;
  bool writing_ = false;
  bool closed_ = false;
};

uint64_t WsSession::latched_stamp(size_t topic, bool) const { return srv_.latched_stamp_ns[topic]; }

// ---- HTTP session -----------------------------------------------------------------------

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(Server::Impl& srv, tcp::socket&& socket) : srv_(srv), stream_(std::move(socket)) {}

  void run() { do_read(); }

 private:
  void do_read() {
    parser_.emplace();
    const auto limit = static_cast<uint64_t>(srv_.settings.max_request_bytes);
    parser_->body_limit(limit);
    parser_->header_limit(static_cast<uint32_t>(limit));
    stream_.expires_after(std::chrono::seconds(10));
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream) return shutdown();
    if (ec == http::error::body_limit || ec == http::error::header_limit) {
      return reply(http::status::payload_too_large,
                   "request larger than viewer.max_request_bytes\n", "text/plain", false, 11);
    }
    if (ec) {
      // Malformed request or timeout: Beast's parser said no; answer 400 if we can.
      if (ec == beast::error::timeout) return shutdown();
      return reply(http::status::bad_request, "malformed HTTP request: " + ec.message() + "\n",
                   "text/plain", false, 11);
    }
    auto req = parser_->release();
    if (websocket::is_upgrade(req)) return upgrade(std::move(req));
    const unsigned version = req.version();
    const bool keep = req.keep_alive();
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      return reply(http::status::method_not_allowed, "GET or HEAD only\n", "text/plain", keep,
                   version);
    }
    std::string rel;
    const std::string why = resolve_asset(std::string(req.target()), &rel);
    if (!why.empty()) {
      return reply(http::status::not_found, "not an asset of the operator page: " + why + "\n",
                   "text/plain", keep, version);
    }
    std::ifstream f(srv_.www_dir + "/" + rel, std::ios::binary);
    if (!f) return reply(http::status::not_found, "no such asset\n", "text/plain", keep, version);
    std::ostringstream body;
    body << f.rdbuf();
    std::string text = body.str();
    if (req.method() == http::verb::head) {
      return reply(http::status::ok, "", content_type(rel), keep, version, text.size());
    }
    reply(http::status::ok, std::move(text), content_type(rel), keep, version);
  }

  void upgrade(http::request<http::string_body> req) {
    if (req.target() != "/") {
      return reply(http::status::not_found, "WebSocket on / only\n", "text/plain", false,
                   req.version());
    }
    bool offered = false;
    const std::string protocols(req[http::field::sec_websocket_protocol]);
    std::stringstream ss(protocols);
    for (std::string p; std::getline(ss, p, ',');) {
      p.erase(0, p.find_first_not_of(' '));
      p.erase(p.find_last_not_of(' ') + 1);
      if (p == kSubprotocol) offered = true;
    }
    if (!offered) {
      return reply(http::status::bad_request,
                   std::string("WebSocket subprotocol ") + kSubprotocol + " required\n",
                   "text/plain", false, req.version());
    }
    int open = srv_.pending_upgrades;
    for (const auto& s : srv_.sessions) open += s->closed() ? 0 : 1;
    if (open >= srv_.settings.max_clients) {
      return reply(http::status::service_unavailable,
                   "viewer.max_clients = " + std::to_string(srv_.settings.max_clients) +
                       " clients connected\n",
                   "text/plain", false, req.version());
    }
    ++srv_.pending_upgrades;
    ++srv_.stats.clients_total;
    auto ws = std::make_shared<WsSession>(srv_, stream_.release_socket(), srv_.next_client++);
    ws->run(std::move(req));
  }

  void reply(http::status status, std::string body, const char* type, bool keep, unsigned version,
             size_t head_length = 0) {
    auto res = std::make_shared<http::response<http::string_body>>(status, version);
    res->set(http::field::server, "kite-viewer");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-cache");
    res->set("X-Content-Type-Options", "nosniff");
    res->keep_alive(keep);
    res->body() = std::move(body);
    res->prepare_payload();
    if (head_length > 0) res->content_length(head_length);
    stream_.expires_after(std::chrono::seconds(10));
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res, keep](beast::error_code ec, size_t) {
                        if (ec) return;
                        if (!keep) return self->shutdown();
                        self->buffer_.consume(self->buffer_.size());
                        self->do_read();
                      });
  }

  void shutdown() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  Server::Impl& srv_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void Server::Impl::do_accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (stopped) return;
    if (!ec) {
      std::make_shared<HttpSession>(*this, std::move(socket))->run();
    } else {
      log->warn("accept: {}", ec.message());
    }
    do_accept();
  });
}

void Server::Impl::fan_out(const Hub::Item& item, uint64_t now) {
  if (item.topic >= topics.size()) return;
  TopicChannels& tc = topics[item.topic];
  const bool is_health = tc.cdr.topic == "system/health";
  auto cdr = std::make_shared<const std::string>(item.data);
  bool any_json = false;
  for (const auto& s : sessions) {
    if (!s->open()) continue;
    const int64_t sub = s->subscription_of(tc.cdr.id);
    if (sub >= 0) s->send_sample(static_cast<uint32_t>(sub), item.stamp_ns, cdr, tc.periodic);
    any_json = any_json || s->subscription_of(tc.json.id) >= 0;
  }
  const uint64_t min_gap = static_cast<uint64_t>(1e9 / settings.json_rate_hz);
  std::shared_ptr<const std::string> json;
  // JSON twin: decoded once per sample for all clients, by the schema-driven decoder of
  // the recordings (one decoding rule); the 100 Hz topics at most json_rate_hz.
  const bool want_json = !tc.periodic || (any_json && now - last_json_ns[item.topic] >= min_gap);
  if (want_json) {
    mcap::Json j;
    const mcap::Status st =
        tc.decoder.decode(reinterpret_cast<const uint8_t*>(item.data.data()), item.data.size(), j);
    if (st.ok()) {
      json = std::make_shared<const std::string>(
          j.dump(-1, ' ', false, mcap::Json::error_handler_t::replace));
      last_json_ns[item.topic] = now;
    } else {
      log->warn("{}: sample does not decode: {}", tc.cdr.topic, st.message);
    }
  }
  if (json && any_json) {
    for (const auto& s : sessions) {
      if (!s->open()) continue;
      const int64_t sub = s->subscription_of(tc.json.id);
      if (sub >= 0) s->send_sample(static_cast<uint32_t>(sub), item.stamp_ns, json, tc.periodic);
    }
  }
  if (!tc.periodic) {
    if (is_health) {
      health_cdr.emplace_back(item.stamp_ns, cdr);
      if (json) health_json.emplace_back(item.stamp_ns, json);
      while (health_cdr.size() > 16) health_cdr.pop_front();
      while (health_json.size() > 16) health_json.pop_front();
    } else {
      latched_cdr[item.topic] = cdr;
      if (json) latched_json[item.topic] = json;
      latched_stamp_ns[item.topic] = item.stamp_ns;
    }
  }
}

void Server::Impl::on_tick() {
  const uint64_t now = steady_ns();
  hub.drain([&](const Hub::Item& item) { fan_out(item, now); });
  const uint64_t after = steady_ns();  // writes started during the fan-out are not late
  for (const auto& s : sessions) s->check_stall(after);
  sessions.erase(std::remove_if(sessions.begin(), sessions.end(),
                                [](const std::shared_ptr<WsSession>& s) { return s->closed(); }),
                 sessions.end());
  if (stopped) return;
  tick.expires_after(kDrainPeriod);
  tick.async_wait([this](beast::error_code ec) {
    if (!ec) on_tick();
  });
}

// ---- Server -----------------------------------------------------------------------------

Server::Server(const ViewerSettings& settings, std::string www_dir,
               std::vector<TopicChannels> topics, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(settings, std::move(www_dir), std::move(topics),
                                   std::move(log))) {}

Server::~Server() { stop(); }

std::string Server::start() {
  auto& im = *impl_;
  beast::error_code ec;
  const auto addr = net::ip::make_address_v4(im.settings.address, ec);
  if (ec) return "viewer.address = " + im.settings.address + ": " + ec.message();
  const tcp::endpoint ep(addr, im.settings.port);
  im.acceptor.open(ep.protocol(), ec);
  if (!ec) im.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) im.acceptor.bind(ep, ec);
  if (!ec) im.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    return "cannot listen on " + im.settings.address + ":" + std::to_string(im.settings.port) +
           ": " + ec.message() + " (viewer.address, viewer.port)";
  }
  im.do_accept();
  im.on_tick();
  return {};
}

void Server::run_for(std::chrono::milliseconds d) { impl_->ioc.run_for(d); }

void Server::stop() {
  if (!impl_ || impl_->stopped) return;
  impl_->stopped = true;
  beast::error_code ec;
  impl_->acceptor.close(ec);
  impl_->tick.cancel();
  for (const auto& s : impl_->sessions) s->close("server stopping");
  impl_->ioc.run_for(std::chrono::milliseconds(50));
  impl_->sessions.clear();
}

Hub& Server::hub() { return impl_->hub; }

ServerStats Server::stats() const {
  ServerStats s = impl_->stats;
  for (const auto& c : impl_->sessions) s.messages_dropped += c->queue().dropped();
  s.hub_dropped = impl_->hub.dropped();
  return s;
}

int Server::clients() const {
  int n = 0;
  for (const auto& s : impl_->sessions) n += s->closed() ? 0 : 1;
  return n;
}

}  // namespace kite::viewer
