// The paper's flat markup: a sequence of self-closing elements, no root
// element needed, typographic quotes (“ ” ‘ ’ as copied from the PDF)
// accepted. Parsed with pugixml as a fragment; each tag is read by its own
// reader (markup/tags.hpp); every problem is reported as FILE:LINE:COL with
// what to change.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include <pugixml.hpp>

#include "markup/tags.hpp"
#include "mien/frontend/plan.hpp"
#include "mien/frontend/script.hpp"
#include "names.hpp"
#include "source_map.hpp"

namespace mien::frontend {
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

void parse(const std::string& path, const SourceMap& map, std::string& buffer, Script& script,
           std::vector<Diagnostic>& errors) {
  pugi::xml_document doc;
  const unsigned flags = (pugi::parse_default | pugi::parse_fragment) & ~pugi::parse_eol;
  const pugi::xml_parse_result res = doc.load_buffer_inplace(buffer.data(), buffer.size(), flags, pugi::encoding_utf8);
  if (!res) {
    errors.push_back(map.error(static_cast<std::size_t>(res.offset),
                               std::string("malformed markup: ") + res.description() +
                                   "; elements look like <MOVEMENT channel=\"emotion\" time=\"0\" duration=\"1\" .../>"));
    return;
  }
  const char* base = buffer.data();
  const std::vector<Element> elements = collect_elements(doc, base, map, errors);
  MarkupContext context{path, script, {}, std::nullopt, 100};
  const auto is_config = [](const Element& e) { return e.reader->read == read_config; };
  for (const Element& e : elements)
    if (is_config(e)) e.reader->read(ElementReader(e.node, base, map, errors), context);
  for (const Element& e : elements)
    if (!is_config(e)) e.reader->read(ElementReader(e.node, base, map, errors), context);
  if (errors.empty()) build_plan(std::move(context.planned), context.tick_hz, script, errors);
  std::stable_sort(errors.begin(), errors.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.at.line != b.at.line ? a.at.line < b.at.line : a.at.column < b.at.column;
  });
}

}  // namespace

ParseResult parse_script(const std::string& path, std::string text) {
  ParseResult result;
  result.script.path = path;
  const std::string original = text;
  const SourceMap map(original);
  if (const auto bad = find_binary(original)) {
    result.errors.push_back(map.error(*bad, "this is not a text script (a NUL, control or invalid UTF-8 byte); "
                                            "scripts are UTF-8 markup"));
    return result;
  }
  straighten_quotes(text);
  parse(path, map, text, result.script, result.errors);
  return result;
}

ParseResult load_script(const std::string& path) {
  ParseResult r;
  r.script.path = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.errors.push_back({{1, 1}, std::string("cannot open the script: ") + std::strerror(errno)});
    return r;
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    r.errors.push_back({{1, 1}, "cannot read the script"});
    return r;
  }
  return parse_script(path, std::move(text));
}

}  // namespace mien::frontend
