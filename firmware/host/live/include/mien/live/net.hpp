// The transports of `mien serve` (docs/live.md, "Clients over TCP and
// WebSocket"). Requests come into an Inbox (from the stdin reader thread, or
// the network thread) and the session thread takes them from there; events
// go out through an Outlet, which never blocks the session thread for a
// network client: a client that does not read has its events dropped and
// counted. Neither side ever touches the tick thread.
//
// The network side is Boost.Asio and Boost.Beast (Debian libboost-dev,
// header only): one thread, every socket asynchronous. A connection is
// NDJSON over TCP, or, when its first bytes are an HTTP GET with an
// Upgrade, WebSocket, each text message one request and each event one
// message.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace mien::live {

struct Incoming {
  enum class What : std::uint8_t { line, too_long, closed };
  std::uint32_t client = 0;
  What what = What::line;
  std::string text;  // the request line (line), the error (too_long)
};

// Many producers, one consumer (the session thread).
class Inbox {
 public:
  void push(Incoming in);
  // Waits up to `wait` for something, then moves all there is into out.
  void take(std::vector<Incoming>& out, std::chrono::microseconds wait);
  // Lines from this client not taken yet: its reader waits above a limit
  // (kInboxLinesPerClient), so a flood waits in the socket, not in memory.
  std::size_t pending(std::uint32_t client) const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Incoming> queue_;
  std::map<std::uint32_t, std::size_t> pending_;
};

inline constexpr std::size_t kInboxLinesPerClient = 256;

class Outlet {
 public:
  virtual ~Outlet() = default;
  // One event line (with its newline) to a client.
  virtual void send(std::uint32_t client, const std::string& line) = 0;
  // Events dropped for this client because it did not read them.
  virtual std::uint64_t dropped(std::uint32_t /*client*/) const { return 0; }
};

struct ListenOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 0;  // 0: any free port (printed on stderr)
  std::string token;       // non-empty: each connection's first line (message) must be it
  std::size_t max_clients = 8;
  std::size_t queue_bytes = 1 << 20;  // a client's unsent events; more are dropped and counted
  // SIGINT and SIGTERM stop the server (stopping()); false: someone else's
  // (a rig's handler stops its output, and the session ends with it).
  bool take_signals = true;
};

// "HOST:PORT" ([::1]:PORT for IPv6): false with a message when it is not one.
bool parse_listen(const std::string& text, ListenOptions& out, std::string& error);
// Whether the address is a loopback one (127.0.0.0/8, ::1).
bool is_loopback(const std::string& address);

class NetServer final : public Outlet {
 public:
  // Binds and starts the network thread; nullptr with a message when it
  // cannot (the address is taken, not an address).
  static std::unique_ptr<NetServer> open(const ListenOptions& options, Inbox& inbox, std::string& error);
  ~NetServer() override;
  NetServer(const NetServer&) = delete;
  NetServer& operator=(const NetServer&) = delete;

  std::uint16_t port() const;
  void send(std::uint32_t client, const std::string& line) override;
  std::uint64_t dropped(std::uint32_t client) const override;
  std::size_t clients() const;
  // SIGINT or SIGTERM came: the session should end.
  bool stopping() const;

  struct Impl;

 private:
  explicit NetServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mien::live
