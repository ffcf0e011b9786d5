// JSON with the line and column of every value, for readers whose errors
// must point into the user's file (Rhubarb cues, a live session's marks).
//
// Parsed by nlohmann-json (Debian nlohmann-json3-dev), which checks the
// grammar and decodes strings, through its SAX interface: nlohmann 3.11
// keeps no positions in its values, so the reader feeds it through an
// input adapter that counts lines and columns and places each SAX event at
// the token it came from. This header does not include nlohmann's (a heavy
// header); only json_reader.cpp does.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "mien/diagnostic.hpp"

namespace mien::speech {

struct JsonNode {
  enum class Kind { null, boolean, number, string, array, object } kind = Kind::null;
  Position at;           // where the value starts (an object or array: its bracket)
  bool boolean = false;  // Kind::boolean
  double number = 0;     // Kind::number
  bool integer = false;  // Kind::number written without a fraction or exponent
  std::string text;      // Kind::string, decoded UTF-8
  std::vector<JsonNode> items;  // Kind::array
  // Kind::object, in file order: keys[i] (at key_at[i]) names values[i].
  std::vector<std::string> keys;
  std::vector<Position> key_at;
  std::vector<JsonNode> values;

  const JsonNode* member(std::string_view name) const {
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == name) return &values[i];
    return nullptr;
  }
};

// One JSON document (RFC 8259, strict), or the diagnostic at the line and
// column (in characters) where it stops being JSON. Refused besides the
// grammar: a key twice in one object, nesting deeper than 64.
// `first`: the position of the text's first character (its place in a
// larger text: a line of NDJSON); later lines count columns from 1.
Expected<JsonNode> read_json(std::string_view text, Position first = {1, 1});

}  // namespace mien::speech
