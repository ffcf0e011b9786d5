#include "commands/render_stills.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "commands/sim.hpp"
#include "mien/compose/session.hpp"
#include "mien/sim/bitmap_font.hpp"
#include "mien/sim/contact_sheet.hpp"
#include "mien/sim/face_renderer.hpp"
#include "mien/sim/png.hpp"

namespace mien::cli {
namespace {

namespace fs = std::filesystem;

struct Event {
  Position at;
  std::string tag;   // lower case ("emotiondisplay"), "event" if the source does not say
  std::string what;  // what it shows ("happiness 1.0", "brow_raise"), empty if the tag does not say
  Tick apex = 0;
};

// The tag's name at `at` in the script's text (the reader's positions point at a tag's '<').
std::string tag_name(const std::vector<std::string>& lines, Position at) {
  if (at.line < 1 || static_cast<std::size_t>(at.line) > lines.size()) return "event";
  const std::string& line = lines[static_cast<std::size_t>(at.line) - 1];
  std::size_t i = line.find('<', static_cast<std::size_t>(std::max(0, at.column - 1)));
  if (i == std::string::npos) i = line.rfind('<', static_cast<std::size_t>(std::max(0, at.column - 1)));
  if (i == std::string::npos) return "event";
  std::string name;
  for (++i; i < line.size() && std::isalpha(static_cast<unsigned char>(line[i])); ++i)
    name += static_cast<char>(std::tolower(static_cast<unsigned char>(line[i])));
  return name.empty() ? "event" : name;
}

// What the tag at `at` shows, from its attributes: an EMOTIONDISPLAY's
// emotions with their intensities ("happiness 1.0"), another tag's type
// ("brow_raise"), or nothing. The script was read and checked already; this
// reads only the label's words from the tag's text (up to its '>', at most
// five lines), straight or typographic quotes as the reader takes them.
std::string tag_what(const std::vector<std::string>& lines, Position at, const std::string& tag) {
  if (at.line < 1 || static_cast<std::size_t>(at.line) > lines.size()) return "";
  std::string text;
  for (std::size_t l = static_cast<std::size_t>(at.line) - 1; l < lines.size() && l < static_cast<std::size_t>(at.line) + 4; ++l) {
    text += lines[l] + ' ';
    if (lines[l].find('>') != std::string::npos) break;
  }
  text = text.substr(0, text.find('>'));
  static const std::regex attribute(R"((\w+)\s*=\s*(?:"|\xE2\x80\x9C|')(.*?)(?:"|\xE2\x80\x9D|'))");
  static const char* const emotions[] = {"happiness", "sadness", "surprise", "fear", "anger", "disgust"};
  std::string what, type;
  for (std::sregex_iterator it(text.begin(), text.end(), attribute), end; it != end; ++it) {
    std::string name = (*it)[1].str();
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name == "type") type = (*it)[2].str();
    if (tag == "emotiondisplay" && std::find(std::begin(emotions), std::end(emotions), name) != std::end(emotions))
      what += (what.empty() ? "" : " + ") + name + " " + (*it)[2].str();
  }
  return tag == "emotiondisplay" ? what : type;
}

Tick plateau_middle(const MovementSpec& m) {
  const Tick full = m.start + m.onset, release = m.end - m.offset;
  const Tick mid = release > full ? (full + release) / 2 : full;
  return std::clamp<Tick>(mid, m.start, m.end > m.start ? m.end - 1 : m.start);
}

std::int64_t strength(const MovementSpec& m) {
  std::int64_t s = 0;
  for (auto v : m.target) s += v < 0 ? -v : v;
  return s;
}

std::vector<Event> script_events(const script::Script& script) {
  std::vector<std::string> lines;
  std::ifstream in(script.path, std::ios::binary);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  // Movement tags: the movements one tag made share its position.
  std::map<std::pair<int, int>, const MovementSpec*> strongest;
  for (const auto& m : script.movements) {
    if (m.at.line < 1) continue;  // made by the generators, not by a tag
    const auto key = std::make_pair(m.at.line, m.at.column);
    auto [it, added] = strongest.emplace(key, &m.spec);
    if (!added && strength(m.spec) > strength(*it->second)) it->second = &m.spec;
  }
  std::vector<Event> events;
  for (const auto& [key, m] : strongest) events.push_back({{key.first, key.second}, "", "", plateau_middle(*m)});
  // PHONEME tags: the middle of their segments (Q8 ticks).
  for (std::size_t u = 0; u < script.utterances.size(); ++u) {
    std::int64_t first = -1, last = -1;
    for (const LipSegment& s : script.segments) {
      const std::size_t id = s.utterance < script.utterance_of_segment_id.size()
                                 ? script.utterance_of_segment_id[s.utterance] : script.utterances.size();
      if (id != u) continue;
      if (first < 0) first = s.start;
      last = std::max<std::int64_t>(last, s.end);
    }
    if (first >= 0) events.push_back({script.utterances[u].at, "", "", static_cast<Tick>((first + last) / 2 / 256)});
  }
  for (Event& e : events) {
    e.tag = tag_name(lines, e.at);
    e.what = tag_what(lines, e.at, e.tag);
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.apex != b.apex ? a.apex < b.apex : a.at.line < b.at.line;
  });
  // The face before anything moves, to judge every still against: tick 0,
  // unless an event's apex is there already.
  if (!events.empty() && events.front().apex > 0) events.insert(events.begin(), Event{{0, 0}, "rest", "", 0});
  return events;
}

// The still with a label band under the face: "emotiondisplay happiness 1.0 1.20 s (line 7)".
sim::Image labelled(const sim::Image& face, const std::string& label) {
  const int scale = face.width >= 400 ? 2 : 1;
  const int band = (sim::kGlyphHeight + 6) * scale;
  sim::Image out(face.width, face.height + band, sim::Rgb{255, 255, 255});
  sim::blit(face, out, 0, 0);
  sim::draw_text(out, 4 * scale, face.height + 3 * scale, label, sim::Rgb{20, 20, 20}, scale);
  return out;
}

}  // namespace

int render_stills(const StillsOptions& o, std::ostream& out, std::ostream& err) {
  compose::LoadedScript loaded;
  if (const int code = compose::load_for_run(o.file, {}, loaded, err); code != firmware::kExitOk) return code;
  const script::Script& script = loaded.script;
  const std::vector<Event> events = script_events(script);
  if (events.empty()) {
    err << "mien: error: " << o.file
        << " has no events to still (no EMOTIONDISPLAY, MOVEMENT, CONVSIGNAL, BLINK or PHONEME tag)\n";
    return firmware::kExitBadInput;
  }
  std::vector<hal::SimFrame> frames;
  if (!collect_frames(script, script.config.tick_hz, frames, err)) return firmware::kExitFailure;
  std::error_code ec;
  fs::create_directories(o.dir, ec);
  if (ec || !fs::is_directory(o.dir)) {
    err << "mien: cannot create " << o.dir << ": " << (ec ? ec.message() : "not a directory") << '\n';
    return firmware::kExitFailure;
  }
  sim::FaceRenderer face(o.width, o.height);
  std::vector<sim::LabelledFrame> sheet;
  const int thumb = o.width >= 400 ? 3 : (o.width >= 200 ? 2 : 1);
  std::string error;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(e.apex), frames.size() - 1);
    sim::Params params;
    for (std::size_t p = 0; p < params.size(); ++p) params[p] = frames[k].value[p];
    const double t = double(frames[k].tick) / script.config.tick_hz;
    const std::string what = e.what.empty() ? "" : " " + e.what;
    const std::string where = e.at.line > 0 ? " (line " + std::to_string(e.at.line) + ")" : "";
    const sim::Image still = labelled(face.render(params), e.tag + what + " " + sim::format_seconds(t) + where);
    char name[64];
    std::snprintf(name, sizeof name, "still_%02zu_%s.png", i, e.tag.c_str());
    if (!sim::write_png((fs::path(o.dir) / name).string(), still, error)) {
      err << "mien: " << error << '\n';
      return firmware::kExitFailure;
    }
    // Under each thumbnail what it shows, else the tag and its time.
    sheet.push_back({!e.what.empty() ? e.what : e.at.line > 0 ? e.tag + " " + sim::format_seconds(t) : e.tag,
                     sim::downscale(still, thumb)});
  }
  if (!sim::write_png((fs::path(o.dir) / "sheet.png").string(), sim::labelled_sheet(sheet, 4), error)) {
    err << "mien: " << error << '\n';
    return firmware::kExitFailure;
  }
  out << o.dir << ": " << events.size() << " stills (still_00_" << events[0].tag << ".png ...), sheet.png\n";
  return firmware::kExitOk;
}

}  // namespace mien::cli
