// The paper's flat markup: a sequence of self-closing elements, no root
// element needed, typographic quotes (“ ” ‘ ’ as copied from the PDF)
// accepted. Parsed with pugixml as a fragment; each tag is read by its own
// reader (markup/tags.hpp); every problem is reported as FILE:LINE:COL with
// what to change.
#include <algorithm>
#include <cstring>
#include <optional>
#include <string_view>

#include <pugixml.hpp>

#include "markup/tags.hpp"
#include "mien/text_encoding.hpp"
#include "mien/script/plan.hpp"
#include "mien/script/script.hpp"
#include "mien/hal/whole_file.hpp"
#include "mien/script/names.hpp"
#include "source_map.hpp"

namespace mien::script {
namespace {

struct TagReader {
  const char* name;
  void (*read)(const ElementReader& r, MarkupContext& context);
};

// Every tag the markup knows, in the order messages list them. CONFIG is
// read before the others (the tick rate applies to all of them).
constexpr TagReader kTags[] = {
    {"CONFIG", read_config},  {"MOVEMENT", read_movement}, {"EMOTIONDISPLAY", read_emotion_display},
    {"PHONEME", read_phoneme}, {"BLINK", read_blink},      {"CONVSIGNAL", read_convsignal},
    {"GAZE", read_gaze},      {"HEAD", read_head},
};

const TagReader* tag_reader(std::string_view name) {
  for (const TagReader& t : kTags)
    if (name == t.name) return &t;
  return nullptr;
}

std::string unknown_tag_message(std::string_view name) {
  std::string known;
  std::vector<std::string> names;
  for (const TagReader& t : kTags) {
    known += (known.empty() ? "" : ", ") + std::string(t.name);
    names.emplace_back(t.name);
  }
  return "unknown tag <" + std::string(name) + ">; this version knows " + known + suggest(name, names);
}

// The elements of a fragment with their readers; problems with the
// document's shape (stray text, nested or unknown tags) reported.
struct Element {
  pugi::xml_node node;
  const TagReader* reader;
};

std::vector<Element> collect_elements(const pugi::xml_document& doc, const char* base, const SourceMap& map,
                                      std::vector<Diagnostic>& errors) {
  std::vector<Element> elements;
  for (pugi::xml_node n = doc.first_child(); n; n = n.next_sibling()) {
    if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata) {
      if (!trim(n.value()).empty())
        errors.push_back(map.error(static_cast<std::size_t>(n.value() - base),
                                   "text outside a tag; scripts are a sequence of tags such as <MOVEMENT .../>"));
      continue;
    }
    if (n.type() != pugi::node_element) continue;  // comments, declarations
    const ElementReader r(n, base, map, errors);
    if (n.first_child()) {
      r.error(std::string("<") + n.name() + "> must be a single self-closing tag (<" + n.name() +
              " ... />); tags do not nest");
      continue;
    }
    const TagReader* reader = tag_reader(n.name());
    if (reader == nullptr) r.error(unknown_tag_message(n.name()));
    else elements.push_back({n, reader});
  }
  return elements;
}

// Quote marks a word processor or another language's typography puts where
// the markup needs " or ' (“ ” ‘ ’ are read as straight quotes already).
constexpr const char* kForeignQuotes[] = {"\xE2\x80\x9E", "\xE2\x80\x9A", "\xC2\xAB", "\xC2\xBB", "\xE2\x80\xB9",
                                          "\xE2\x80\xBA", "\xE2\x80\xB3", "\xE2\x80\xB2", "\xEF\xBC\x82", "\xEF\xBC\x87"};

// What to change for a markup error pugixml found at offset of text (the
// original bytes): a quote it does not know, an apostrophe inside a value
// quoted with ‘ ’, or the usual shape of a tag.
std::string malformed_hint(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  for (const char* q : kForeignQuotes)
    if (text.compare(offset, std::strlen(q), q) == 0)
      return "; " + std::string(q) + " is not a quote the markup reads: write attribute values in straight quotes, "
             "channel=\"emotion\"";
  const std::size_t line_start = text.rfind('\n', offset == 0 ? 0 : offset - 1);
  const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
  const std::string line = text.substr(from, text.find('\n', from) - from);
  if (line.find("\xE2\x80\x98") != std::string::npos || line.find("\xE2\x80\x99") != std::string::npos)
    return "; \xE2\x80\x98 \xE2\x80\x99 work as ' ', so an apostrophe \xE2\x80\x99 inside a value ends it: quote that value "
           "with straight double quotes, text=\"I\xE2\x80\x99m here\"";
  return "; elements look like <MOVEMENT channel=\"emotion\" time=\"0\" duration=\"1\" .../>";
}

// A tag left open (<MOVEMENT ...> instead of <MOVEMENT .../>) makes pugixml
// fail further on, at a closing tag or the end of the file. Tags never nest
// in a script, so the first start tag that is not self-closing is where the
// fix goes. text has its typographic quotes straightened.
std::optional<std::size_t> first_open_tag(const std::string& text) {
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    const auto skip_to = [&](const char* end) {
      const std::size_t e = text.find(end, i);
      return e == std::string::npos ? text.size() : e + std::strlen(end);
    };
    if (text.compare(i, 4, "<!--") == 0) i = skip_to("-->");
    else if (text.compare(i, 2, "<?") == 0) i = skip_to("?>");
    else if (text.compare(i, 2, "<!") == 0 || text.compare(i, 2, "</") == 0) i = skip_to(">");
    else {
      char quote = 0;
      std::size_t k = i + 1;
      for (; k < text.size(); ++k) {
        const char c = text[k];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (k >= text.size() || text[k - 1] != '/') return i;
      i = k + 1;
    }
  }
  return std::nullopt;
}

void parse(const std::string& path, const SourceMap& map, std::string& buffer, Script& script,
           std::vector<Diagnostic>& errors, int tick_hz) {
  pugi::xml_document doc;
  const unsigned flags = (pugi::parse_default | pugi::parse_fragment) & ~pugi::parse_eol;
  const pugi::xml_parse_result res = doc.load_buffer_inplace(buffer.data(), buffer.size(), flags, pugi::encoding_utf8);
  if (!res) {
    if (res.status == pugi::status_end_element_mismatch) {
      std::string straightened = map.text();
      straighten_quotes(straightened);
      if (const auto open = first_open_tag(straightened)) {
        std::size_t name_end = *open + 1;
        while (name_end < straightened.size() && std::string_view(" \t\r\n/>").find(straightened[name_end]) == std::string_view::npos)
          ++name_end;
        const std::string name = straightened.substr(*open + 1, name_end - *open - 1);
        errors.push_back(map.error(*open, "<" + name + "> is not closed: end it with /> (<" + name +
                                              " ... />); tags do not nest"));
        return;
      }
    }
    errors.push_back(map.error(static_cast<std::size_t>(res.offset), std::string("malformed markup: ") +
                                                                         res.description() +
                                                                         malformed_hint(map.text(), static_cast<std::size_t>(res.offset))));
    return;
  }
  const char* base = buffer.data();
  const std::vector<Element> elements = collect_elements(doc, base, map, errors);
  MarkupContext context{path, script, {}, std::nullopt, tick_hz};
  const auto is_config = [](const Element& e) { return e.reader->read == read_config; };
  std::vector<Diagnostic> warnings;
  for (const Element& e : elements)
    if (is_config(e)) e.reader->read(ElementReader(e.node, base, map, errors, &warnings), context);
  for (const Element& e : elements)
    if (!is_config(e)) e.reader->read(ElementReader(e.node, base, map, errors, &warnings), context);
  for (const Diagnostic& w : warnings)
    script.warnings.push_back(path + ":" + std::to_string(w.at.line) + ":" + std::to_string(w.at.column) +
                              ": warning: " + w.message);
  if (errors.empty()) build_plan(std::move(context.planned), context.tick_hz, script, errors);
  std::stable_sort(errors.begin(), errors.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.at.line != b.at.line ? a.at.line < b.at.line : a.at.column < b.at.column;
  });
}

}  // namespace

ParseResult parse_script(const std::string& path, std::string text, std::uint16_t tick_hz) {
  ParseResult result;
  result.script.path = path;
  result.script.config = EngineConfig::at_rate(tick_hz);
  const std::string original = text;
  const SourceMap map(original);
  if (const auto bad = find_binary(original)) {
    result.errors.push_back(map.error(*bad, looks_like_utf16(original)
                                                ? "this script is UTF-16; save it as UTF-8 (scripts are UTF-8 markup)"
                                                : "this is not a text script (a NUL, control or invalid UTF-8 byte); "
                                                  "scripts are UTF-8 markup: save it as UTF-8"));
    return result;
  }
  // An empty file is a save that failed or the wrong file; a script whose
  // tags are all commented out is deliberate (one rest frame).
  if (trim(original).empty()) {
    result.errors.push_back({{1, 1}, "the script is empty; write at least one tag, such as "
                                     "<MOVEMENT channel=\"emotion\" time=\"0\" duration=\"1\" zygomatic_major=\"0.5\"/>"});
    return result;
  }
  straighten_quotes(text);
  parse(path, map, text, result.script, result.errors, tick_hz);
  return result;
}

ParseResult load_script(const std::string& path) {
  ParseResult r;
  r.script.path = path;
  std::string text, why;
  switch (hal::read_file_whole(path, text, why)) {
    case hal::FileRead::ok: break;
    case hal::FileRead::cannot_open: r.errors.push_back({{1, 1}, "cannot open the script: " + why}); return r;
    case hal::FileRead::cannot_read: r.errors.push_back({{1, 1}, "cannot read the script: " + why}); return r;
  }
  return parse_script(path, std::move(text));
}

}  // namespace mien::script
