#include "mien/live/net.hpp"

#include <atomic>
#include <csignal>
#include <optional>
#include <thread>
#include <utility>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "mien/live/line_reader.hpp"
#include "mien/live/protocol.hpp"

namespace mien::live {

void Inbox::push(Incoming in) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (in.what != Incoming::What::closed) ++pending_[in.client];
    queue_.push_back(std::move(in));
  }
  ready_.notify_one();
}

void Inbox::take(std::vector<Incoming>& out, std::chrono::microseconds wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (queue_.empty()) ready_.wait_for(lock, wait, [&] { return !queue_.empty(); });
  while (!queue_.empty()) {
    Incoming& in = queue_.front();
    if (in.what != Incoming::What::closed) {
      const auto p = pending_.find(in.client);
      if (p != pending_.end() && --p->second == 0) pending_.erase(p);
    }
    out.push_back(std::move(in));
    queue_.pop_front();
  }
}

std::size_t Inbox::pending(std::uint32_t client) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto p = pending_.find(client);
  return p == pending_.end() ? 0 : p->second;
}

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using error_code = boost::system::error_code;

constexpr std::size_t kReadChunk = 64 * 1024;
constexpr auto kBackoff = std::chrono::milliseconds(2);  // a reader's wait while its lines are not taken

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  return s;
}

// The same time whatever the first difference (a token is a secret).
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size() || b.empty()) return false;
  unsigned diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned>(static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(b[i]));
  return diff == 0;
}

std::string error_line(const std::string& message) {
  Json e = make_event("error", Json());
  e["message"] = message;
  return event_line(e);
}

}  // namespace

class Connection;

struct NetServer::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
  asio::signal_set signals{io};
  ListenOptions options;
  Inbox* inbox = nullptr;
  std::thread thread;
  std::atomic<bool> stop{false};
  mutable std::mutex mutex;  // clients: the network thread adds and removes, the session thread sends
  std::map<std::uint32_t, std::shared_ptr<Connection>> clients;
  std::uint32_t next_id = 1;  // 0 is stdin's

  void accept();
  void remove(std::uint32_t id) {
    std::lock_guard<std::mutex> lock(mutex);
    clients.erase(id);
  }
};

// One client, on the network thread (but enqueue, from the session's).
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(NetServer::Impl& server, tcp::socket socket, std::uint32_t id)
      : server_(server), socket_(std::move(socket)), id_(id), reader_(kMaxRequestBytes), timer_(server.io) {}

  std::uint32_t id() const { return id_; }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

  void start() { detect(); }

  // One error line, then closed (a refused connection never reaches the session).
  void refuse(const std::string& message) {
    refused_ = true;
    enqueue(error_line(message));
  }

  // Any thread. Dropped (and counted) when the client has not read enough.
  void enqueue(const std::string& line) {
    bool kick = false;
    {
      std::lock_guard<std::mutex> lock(out_mutex_);
      if (closed_) return;
      if (out_bytes_ + line.size() > server_.options.queue_bytes) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      out_.push_back(line);
      out_bytes_ += line.size();
      kick = !writing_;
      writing_ = true;
    }
    if (kick) asio::post(server_.io, [self = shared_from_this()] { self->write_next(); });
  }

 private:
  // The first bytes: an HTTP GET is a WebSocket handshake, anything else NDJSON.
  void detect() {
    socket_.async_read_some(in_.prepare(kReadChunk), [self = shared_from_this()](error_code ec, std::size_t n) {
      if (ec) return self->close();
      self->in_.commit(n);
      const std::string_view head(static_cast<const char*>(self->in_.data().data()), self->in_.size());
      const std::string_view get = "GET ";
      if (head.size() < get.size() && get.substr(0, head.size()) == head) return self->detect();
      if (head.substr(0, get.size()) == get) return self->read_http();
      self->feed_tcp();
    });
  }

  void feed_tcp() {
    const auto data = in_.data();
    reader_.feed(static_cast<const char*>(data.data()), data.size());
    in_.consume(in_.size());
    for (LineReader::Line l; reader_.next(l);) {
      if (!l.error.empty()) deliver({}, l.error);
      else if (!l.text.empty()) deliver(std::move(l.text), {});
      if (closed_ || refused_) return;  // a refused connection reads no more
    }
    when_taken([self = shared_from_this()] {
      self->socket_.async_read_some(self->in_.prepare(kReadChunk), [self](error_code ec, std::size_t n) {
        if (ec) return self->close();
        self->in_.commit(n);
        self->feed_tcp();
      });
    });
  }

  void read_http() {
    request_.emplace();
    request_->body_limit(64 * 1024);
    http::async_read(socket_, in_, *request_, [self = shared_from_this()](error_code ec, std::size_t) {
      if (ec || !websocket::is_upgrade(self->request_->get())) {
        self->refuse(ec ? "not an HTTP request: " + ec.message() : "only a WebSocket Upgrade is served over HTTP");
        return;
      }
      self->ws_.emplace(std::move(self->socket_));
      self->ws_->read_message_max(0);  // the 1 MB limit is the session's own (read_ws), so a long message is refused, not fatal
      self->ws_->set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      self->ws_->async_accept(self->request_->get(), [self](error_code e) {
        if (e) return self->close();
        self->request_.reset();
        self->accepting_ = false;
        self->write_next();  // what was queued during the handshake
        self->read_ws();
      });
    });
  }

  void read_ws() {
    when_taken([self = shared_from_this()] {
      self->ws_->async_read_some(self->in_, kReadChunk, [self](error_code ec, std::size_t) {
        if (ec) return self->close();
        if (self->in_.size() > kMaxRequestBytes) {
          self->in_.consume(self->in_.size());
          self->skipping_ = true;
        }
        if (self->ws_->is_message_done()) {
          if (self->skipping_)
            self->deliver({}, "a message of more than " + std::to_string(kMaxRequestBytes) + " bytes; it was dropped");
          else
            self->deliver(trimmed(beast::buffers_to_string(self->in_.data())), {});
          self->in_.consume(self->in_.size());
          self->skipping_ = false;
        }
        if (!self->closed_ && !self->refused_) self->read_ws();
      });
    });
  }

  // Runs next once the session has taken enough of this client's lines.
  template <class F>
  void when_taken(F next) {
    if (server_.inbox->pending(id_) < kInboxLinesPerClient) return next();
    timer_.expires_after(kBackoff);
    timer_.async_wait([self = shared_from_this(), next](error_code ec) {
      if (ec) return self->close();
      self->when_taken(next);
    });
  }

  // A request line, or a line refused by its length. The first is the token when one is asked for.
  void deliver(std::string line, std::string error) {
    if (refused_) return;
    if (!authorized_ && !server_.options.token.empty()) {
      if (error.empty() && same_secret(trimmed(line), server_.options.token)) {
        authorized_ = true;
        return;
      }
      refuse("this server needs its token as a connection's first line (mien serve --token)");
      return;
    }
    authorized_ = true;
    if (!error.empty()) server_.inbox->push({id_, Incoming::What::too_long, std::move(error)});
    else server_.inbox->push({id_, Incoming::What::line, std::move(line)});
  }

  // Network thread. At most one write in flight; writing_ (under the lock)
  // tells enqueue that a write or a kick is coming, so it posts none.
  void write_next() {
    if (in_flight_) return;
    std::string batch;
    bool finished = false;
    {
      std::lock_guard<std::mutex> lock(out_mutex_);
      if (closed_ || accepting()) return;  // the handshake's completion writes what waits
      if (out_.empty()) {
        writing_ = false;
        finished = refused_;
      }
      // WebSocket: one event a message; TCP: everything waiting in one write.
      while (!out_.empty()) {
        std::string& l = out_.front();
        out_bytes_ -= l.size();
        if (ws_) l.pop_back();  // the newline
        batch += l;
        out_.pop_front();
        if (ws_) break;
      }
    }
    if (finished) shutdown();  // outside the lock: close() takes it
    if (batch.empty()) return;
    write_buffer_ = std::move(batch);
    in_flight_ = true;
    const auto done = [self = shared_from_this()](error_code ec, std::size_t) {
      self->in_flight_ = false;
      if (ec) return self->close();
      self->write_next();
    };
    if (ws_) {
      ws_->text(true);
      ws_->async_write(asio::buffer(write_buffer_), done);
    } else {
      asio::async_write(socket_, asio::buffer(write_buffer_), done);
    }
  }

  bool accepting() const { return ws_.has_value() && accepting_; }

  void shutdown() {
    error_code ignored;
    tcp::socket& s = ws_ ? beast::get_lowest_layer(*ws_) : socket_;
    s.shutdown(tcp::socket::shutdown_both, ignored);
    s.close(ignored);
    close();
  }

  void close() {
    {
      std::lock_guard<std::mutex> lock(out_mutex_);
      if (closed_) return;
      closed_ = true;
      out_.clear();
      out_bytes_ = 0;
    }
    error_code ignored;
    timer_.cancel();
    tcp::socket& s = ws_ ? beast::get_lowest_layer(*ws_) : socket_;
    s.close(ignored);
    if (registered()) server_.inbox->push({id_, Incoming::What::closed, {}});
    server_.remove(id_);
  }

  bool registered() const { return id_ != 0; }

  NetServer::Impl& server_;
  tcp::socket socket_;
  std::optional<websocket::stream<tcp::socket>> ws_;
  std::optional<http::request_parser<http::empty_body>> request_;
  std::uint32_t id_;
  LineReader reader_;
  asio::steady_timer timer_;
  beast::flat_buffer in_;
  bool skipping_ = false;      // WebSocket: the message being read is over the limit
  bool authorized_ = false;
  bool accepting_ = true;      // WebSocket: the handshake is not done
  bool refused_ = false;       // close once the error line is written
  std::string write_buffer_;
  bool in_flight_ = false;

  mutable std::mutex out_mutex_;  // out_, out_bytes_, writing_, closed_: enqueue comes from the session thread
  std::deque<std::string> out_;
  std::size_t out_bytes_ = 0;
  bool writing_ = false;
  bool closed_ = false;
  std::atomic<std::uint64_t> dropped_{0};
};

void NetServer::Impl::accept() {
  acceptor.async_accept([this](error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) {
      std::shared_ptr<Connection> c;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (clients.size() >= options.max_clients) {
          c = std::make_shared<Connection>(*this, std::move(socket), 0);  // 0: never registered
        } else {
          c = std::make_shared<Connection>(*this, std::move(socket), next_id++);
          clients.emplace(c->id(), c);
        }
      }
      if (c->id() == 0)
        c->refuse("this server takes at most " + std::to_string(options.max_clients) + " clients at a time");
      else
        c->start();
    }
    accept();
  });
}

bool is_loopback(const std::string& address) {
  error_code ec;
  const auto a = asio::ip::make_address(address, ec);
  return !ec && a.is_loopback();
}

bool parse_listen(const std::string& text, ListenOptions& out, std::string& error) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon + 1 == text.size()) {
    error = "--listen " + text + ": not ADDRESS:PORT (e.g. 127.0.0.1:8765)";
    return false;
  }
  std::string host = text.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host == "localhost") host = "127.0.0.1";
  error_code ec;
  asio::ip::make_address(host, ec);
  if (ec) {
    error = "--listen " + text + ": '" + host + "' is not an IP address (names are not looked up)";
    return false;
  }
  const std::string port = text.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 || std::stoul(port) > 65535) {
    error = "--listen " + text + ": the port is a number in [0, 65535] (0: any free one)";
    return false;
  }
  out.address = host;
  out.port = static_cast<std::uint16_t>(std::stoul(port));
  return true;
}

NetServer::NetServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::unique_ptr<NetServer> NetServer::open(const ListenOptions& options, Inbox& inbox, std::string& error) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->inbox = &inbox;
  error_code ec;
  const tcp::endpoint at(asio::ip::make_address(options.address, ec), options.port);
  if (!ec) impl->acceptor.open(at.protocol(), ec);
  if (!ec) impl->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(at, ec);
  if (!ec) impl->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    error = "--listen " + options.address + ":" + std::to_string(options.port) + ": " + ec.message();
    return nullptr;
  }
  Impl& s = *impl;
  if (options.take_signals) {
    s.signals.add(SIGINT, ec);
    if (!ec) s.signals.add(SIGTERM, ec);
    if (ec) {
      error = "--listen: cannot take SIGINT and SIGTERM: " + ec.message();
      return nullptr;
    }
    s.signals.async_wait([&s](error_code e, int) {
      if (!e) s.stop.store(true, std::memory_order_release);
    });
  }
  s.accept();
  s.thread = std::thread([&s] { s.io.run(); });
  return std::unique_ptr<NetServer>(new NetServer(std::move(impl)));
}

NetServer::~NetServer() {
  impl_->io.stop();
  impl_->thread.join();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->clients.clear();
}

std::uint16_t NetServer::port() const {
  error_code ec;
  return impl_->acceptor.local_endpoint(ec).port();
}

void NetServer::send(std::uint32_t client, const std::string& line) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto c = impl_->clients.find(client);
  if (c != impl_->clients.end()) c->second->enqueue(line);
}

std::uint64_t NetServer::dropped(std::uint32_t client) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto c = impl_->clients.find(client);
  return c == impl_->clients.end() ? 0 : c->second->dropped();
}

std::size_t NetServer::clients() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

bool NetServer::stopping() const { return impl_->stop.load(std::memory_order_acquire); }

}  // namespace mien::live
