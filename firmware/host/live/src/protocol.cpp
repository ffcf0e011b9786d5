#include "mien/live/protocol.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "mien/did_you_mean.hpp"
#include "mien/speech/json_reader.hpp"

namespace mien::live {
namespace {

// Characters (UTF-8 code points) in the first `bytes` bytes: diagnostics count columns in characters.
int column_at_byte(std::string_view line, std::size_t bytes) {
  int column = 1;
  for (std::size_t i = 0; i < bytes && i < line.size(); ++i)
    if ((static_cast<unsigned char>(line[i]) & 0xC0u) != 0x80u) ++column;
  return column;
}

// The byte offset of the first invalid UTF-8 sequence, or npos.
std::size_t invalid_utf8_at(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size() || (n == 2 && c < 0xC2) || (n == 4 && c > 0xF4)) return i;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0u) != 0x80u) return i;
    const auto c1 = static_cast<unsigned char>(n > 1 ? s[i + 1] : 0);
    if ((n == 3 && c == 0xE0 && c1 < 0xA0) || (n == 3 && c == 0xED && c1 >= 0xA0) || (n == 4 && c == 0xF0 && c1 < 0x90) ||
        (n == 4 && c == 0xF4 && c1 >= 0x90))
      return i;  // overlong, a surrogate, or beyond U+10FFFF
    i += n;
  }
  return std::string_view::npos;
}

enum class FieldType { string, number, boolean, object, id, value };

struct Field {
  const char* name;
  FieldType type;
};

struct KindSpec {
  const char* name;
  Kind kind;
  std::vector<Field> fields;  // besides type and id
};

const std::vector<KindSpec>& kinds() {
  static const std::vector<KindSpec> table = {
      {"say", Kind::say,
       {{"text", FieldType::string}, {"voice", FieldType::string}, {"rate", FieldType::number},
        {"emotion", FieldType::object}, {"after", FieldType::id}}},
      {"markup", Kind::markup, {{"markup", FieldType::string}, {"after", FieldType::id}}},
      {"look", Kind::look, {{"yaw", FieldType::number}, {"pitch", FieldType::number}, {"head", FieldType::number}}},
      {"interrupt", Kind::interrupt, {{"after", FieldType::id}, {"release_emotions", FieldType::boolean}}},
      {"state", Kind::state, {}},
      {"subscribe", Kind::subscribe, {{"rate", FieldType::number}, {"format", FieldType::string}}},
      {"marks", Kind::marks, {{"marks", FieldType::value}, {"format", FieldType::string}}},
      {"audio_started", Kind::audio_started,
       {{"marks", FieldType::id}, {"time", FieldType::number}, {"clock", FieldType::number}}},
  };
  return table;
}

bool has_type(const Json& v, FieldType t) {
  switch (t) {
    case FieldType::string: return v.is_string();
    case FieldType::number: return v.is_number();
    case FieldType::boolean: return v.is_boolean();
    case FieldType::object: return v.is_object();
    case FieldType::id: return v.is_string() || v.is_number_integer();
    case FieldType::value: return true;  // checked by what reads it (marks)
  }
  return false;
}

const char* type_name(FieldType t) {
  switch (t) {
    case FieldType::string: return "a string";
    case FieldType::number: return "a number";
    case FieldType::boolean: return "true or false";
    case FieldType::object: return "an object";
    case FieldType::id: return "a string or a whole number";
    case FieldType::value: return "a JSON value";
  }
  return "";
}

// Types of the known fields; a warning with a suggestion for the others.
Result<Request, RequestError> check_fields(Request r, const KindSpec& spec) {
  std::vector<std::string> names = {"type", "id"};
  for (const Field& f : spec.fields) names.emplace_back(f.name);
  for (const auto& [key, value] : r.body.items()) {
    if (key == "type" || key == "id") continue;
    const Field* field = nullptr;
    for (const Field& f : spec.fields)
      if (key == f.name) field = &f;
    if (field == nullptr) {
      r.warnings.push_back("request " + std::to_string(r.number) + ": line 1:" +
                           std::to_string(column_of_field(r.line, key)) + ": warning: unknown field '" + key +
                           "' of a " + spec.name + " request, ignored" + did_you_mean(key, names));
      continue;
    }
    if (!has_type(value, field->type))
      return error_at(r, column_of_field(r.line, key),
                      std::string("'") + key + "' must be " + type_name(field->type));
  }
  return r;
}

}  // namespace

RequestError error_at(const Request& r, int column, std::string message) {
  RequestError e;
  e.number = r.number;
  e.id = r.id;
  e.diagnostic.at = {1, column};
  e.diagnostic.message = std::move(message);
  return e;
}

void on_bad_result_access(const RequestError& e, const char* what) {
  std::fprintf(stderr, "mien: internal error: %s (%s)\n", what, e.diagnostic.message.c_str());
  std::abort();
}

std::string RequestError::text() const {
  return "request " + std::to_string(number) + ": line " + std::to_string(diagnostic.at.line) + ":" +
         std::to_string(diagnostic.at.column) + ": error: " + shorten_long_words(diagnostic.message);
}

int column_of_field(std::string_view line, std::string_view field) {
  // Where the value starts, from a reading with positions (a search for the
  // key's text would stop at the same text inside an earlier string). One
  // line's fields are asked for one after another: it is read once.
  thread_local std::string read_line;
  thread_local std::vector<std::pair<std::string, int>> columns;
  thread_local bool read_ok = false;
  if (line != read_line) {
    read_line = std::string(line);
    columns.clear();
    const Expected<speech::JsonNode> doc = speech::read_json(line);
    read_ok = doc && doc->kind == speech::JsonNode::Kind::object;
    if (read_ok)
      for (std::size_t i = 0; i < doc->keys.size(); ++i) columns.emplace_back(doc->keys[i], doc->values[i].at.column);
  }
  if (read_ok) {
    for (const auto& [key, column] : columns)
      if (key == field) return column;
    return 1;
  }
  // Not JSON, or a key twice (nlohmann keeps the last): the first place the key's text is.
  const std::string key = "\"" + std::string(field) + "\"";
  std::size_t at = line.find(key);
  if (at == std::string_view::npos) return 1;
  at += key.size();
  while (at < line.size() && (line[at] == ' ' || line[at] == '\t')) ++at;
  if (at < line.size() && line[at] == ':') ++at;
  while (at < line.size() && (line[at] == ' ' || line[at] == '\t')) ++at;
  return column_at_byte(line, at);
}

Result<Request, RequestError> parse_request(std::string_view line, std::size_t number) {
  Request r;
  r.number = number;
  if (line.size() > kMaxRequestBytes)
    return error_at(r, 1, "the request is " + std::to_string(line.size()) + " bytes, more than the limit of " +
                              std::to_string(kMaxRequestBytes) + "; it was dropped");
  r.line = std::string(line);
  if (const std::size_t bad = invalid_utf8_at(line); bad != std::string_view::npos)
    return error_at(r, column_at_byte(line, bad), "invalid UTF-8 (byte " + std::to_string(bad + 1) + ")");
  try {
    r.body = Json::parse(line);
  } catch (const Json::parse_error& e) {
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    std::string what = e.what();
    const std::size_t colon = what.rfind(": ");
    return error_at(r, column_at_byte(line, byte),
                    "not JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  if (!r.body.is_object()) return error_at(r, 1, "a request is a JSON object: {\"type\": ..., ...}");
  if (const auto id = r.body.find("id"); id != r.body.end()) {
    if (!id->is_string() && !id->is_number_integer())
      return error_at(r, column_of_field(line, "id"), "'id' must be a string or a whole number");
    r.id = *id;
  }
  const auto type = r.body.find("type");
  if (type == r.body.end()) return error_at(r, 1, "a request needs a \"type\"");
  if (!type->is_string()) return error_at(r, column_of_field(line, "type"), "'type' must be a string");
  r.type = type->get<std::string>();
  std::vector<std::string> names;
  for (const KindSpec& k : kinds()) {
    if (r.type == k.name) {
      r.kind = k.kind;
      return check_fields(std::move(r), k);
    }
    names.emplace_back(k.name);
  }
  return error_at(r, column_of_field(line, "type"), "unknown request type '" + r.type + "'" + did_you_mean(r.type, names));
}

Json make_event(std::string_view kind, const Json& id) {
  Json e = Json::object();
  e["event"] = std::string(kind);
  if (!id.is_null()) e["id"] = id;
  return e;
}

std::string event_line(const Json& event) {
  return event.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace mien::live
