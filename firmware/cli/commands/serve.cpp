#include "commands/serve.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "mien/firmware/exit_codes.hpp"
#include "mien/live/serve.hpp"

namespace mien::cli {
namespace {

// The token: the file's first line, without its line end; at least 16 characters.
bool read_token(const std::string& path, std::string& token, std::ostream& err) {
  std::ifstream in(path);
  if (!in || !std::getline(in, token)) {
    err << path << ":1:1: error: cannot read the token\n";
    return false;
  }
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ' || token.back() == '\t')) token.pop_back();
  if (token.size() < 16) {
    err << path << ":1:1: error: a token needs at least 16 characters (e.g. head -c 24 /dev/urandom | base64)\n";
    return false;
  }
  return true;
}

}  // namespace

int run_serve(const ServeCommand& c, std::ostream& err) {
  live::ListenOptions listen;
  if (!c.listen.empty()) {
    std::string error;
    if (c.stdio || !c.replay.empty()) {
      err << "mien: error: --listen serves network clients; it goes with neither --stdio nor --replay\n";
      return firmware::kExitBadInput;
    }
    if (!live::parse_listen(c.listen, listen, error)) {
      err << "mien: error: " << error << "\n";
      return firmware::kExitBadInput;
    }
    if (!c.token.empty() && !read_token(c.token, listen.token, err)) return firmware::kExitBadInput;
    if (listen.token.empty() && !live::is_loopback(listen.address)) {
      err << "mien: error: --listen " << c.listen << ": an address other than loopback needs --token FILE\n";
      return firmware::kExitBadInput;
    }
  } else if (!c.token.empty()) {
    err << "mien: error: --token goes with --listen\n";
    return firmware::kExitBadInput;
  }
  if (c.board != "sim" || !c.headless) {
    err << "mien: error: this build serves --board sim --headless only (the window and the rigs come next)\n";
    return firmware::kExitBadInput;
  }
  live::ServeOptions options;
  options.session.engine = EngineConfig::at_rate(static_cast<std::uint16_t>(c.tick_hz));
  options.session.engine.seed = c.seed;
  options.session.auto_signals = !c.no_auto_signals;
  options.session.idle_life = !c.no_idle;
  options.record = c.record;
  options.frames = c.frames;
  if (!c.replay.empty()) return live::serve_replay(options, c.replay, stdout, err);
  if (!c.listen.empty()) return live::serve_listen(options, listen, err);
  return live::serve_live(options, STDIN_FILENO, stdout, err);
}

}  // namespace mien::cli
