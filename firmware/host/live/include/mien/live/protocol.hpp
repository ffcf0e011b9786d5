// The live session's wire format (docs/live.md): one JSON object per line
// (NDJSON), requests `{"type": KIND, "id": ..., ...}` in, events
// `{"event": KIND, "id": ..., ...}` out. JSON is nlohmann-json (Debian
// nlohmann-json3-dev): maintained, header-only, strict RFC 8259 with UTF-8
// checking, which is what a hand-written reader would have to re-earn.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/diagnostic.hpp"

namespace mien::live {

using Json = nlohmann::json;

inline constexpr std::size_t kMaxRequestBytes = 1 << 20;  // a longer line is refused unread

enum class Kind { say, markup, look, interrupt, state, subscribe, marks, audio_started };

struct Request {
  std::size_t number = 0;  // 1-based, in the order the session received it
  Kind kind = Kind::state;
  std::string type;        // as written
  Json id;                 // string or number as sent; null when none
  Json body;               // the whole object
  std::string line;        // the raw line, for columns and the record
  std::vector<std::string> warnings;  // unknown fields, with a suggestion
};

// What a refused request gets back: the same wording as the CLI's
// diagnostics, "request N: line 1:COL: error: WHAT".
struct RequestError {
  std::size_t number = 0;
  Json id;  // when the line parsed far enough to have one
  Diagnostic diagnostic;
  std::string text() const;
};

// Reading the wrong side of a Result is a programming error (mien/engine/result.hpp).
[[noreturn]] void on_bad_result_access(const RequestError& e, const char* what);

// The error for request r, placed at line 1, this column of its raw line.
RequestError error_at(const Request& r, int column, std::string message);

// Parses and checks one line (without its newline). Fields are checked for
// type and range here; what they mean (markup, text) is the session's.
Result<Request, RequestError> parse_request(std::string_view line, std::size_t number);

// Column (1-based, in characters) where the value of a top-level field
// starts in the raw line, or 1 when it cannot be found.
int column_of_field(std::string_view line, std::string_view field);

// An event object: {"event": kind, "id": id (omitted when null)}.
Json make_event(std::string_view kind, const Json& id);
// One line of output (compact JSON and a newline).
std::string event_line(const Json& event);

}  // namespace mien::live
