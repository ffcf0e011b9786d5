// A say synthesised clause by clause (docs/live.md, "say"): its first
// clause is synthesised, placed and starts playing while the later ones
// wait; each later one (next_clause, between requests) continues exactly
// where the speech before it ends, so the first sound comes after the
// first clause's synthesis, not the whole text's.
#include <algorithm>
#include <cctype>
#include <cstring>

#include "mien/live/session.hpp"
#include "mien/script/plan.hpp"
#include "session_detail.hpp"

namespace mien::live {
namespace {

using detail::number_text;
using detail::seconds;

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

bool spoken(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x80u || std::isalnum(u) != 0;  // any non-ASCII character counts as a letter
  });
}

}  // namespace

// The text's clauses: each up to a clause punctuation (, . ; : ! ?) that a
// space or the end follows, as espeak-ng splits them (it synthesises one
// clause at a time too, and gives a clause alone the same sounds and the
// same pause after it). A piece with no letter or digit stays with the
// clause before it; text with espeak-ng phoneme input ([[...]]) is one.
std::vector<SayClause> split_clauses(const std::string& text) {
  std::vector<SayClause> out;
  if (text.find("[[") != std::string::npos) return {{text, 0}};
  std::size_t from = 0;
  int column = 0, from_column = 0;  // code points
  const auto cut = [&](std::size_t to) {
    std::string piece = text.substr(from, to - from);
    if (!out.empty() && !spoken(piece)) out.back().text += piece;
    else if (!piece.empty()) out.push_back({piece, from_column});
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0u) != 0x80u) ++column;
    if (std::strchr(",.;:!?", text[i]) == nullptr || text[i] == 0) continue;
    if (i + 1 < text.size() && std::isspace(static_cast<unsigned char>(text[i + 1])) == 0) continue;
    cut(i + 1);
    from = i + 1;
    from_column = column;
  }
  if (from < text.size()) cut(text.size());
  if (out.empty()) out.push_back({text, 0});
  return out;
}

std::optional<RequestError> Session::say(const Request& r) {
  const auto text = r.body.find("text");
  if (text == r.body.end()) return error_at(r, 1, "a say request needs \"text\"");
  if (const auto v = r.body.find("rate"); v != r.body.end() && (!v->is_number_integer() || *v < 80 || *v > 450))
    return error_at(r, column_of_field(r.line, "rate"), "'rate' is words per minute, a whole number 80..450");
  std::vector<SayClause> clauses = split_clauses(text->get<std::string>());
  clause_ = {};
  clause_.several = clauses.size() > 1;
  std::optional<RequestError> error = say_clause(r, clauses.front());
  if (!error && clauses.size() > 1) clauses_ = WaitingSay{r, std::move(clauses), 1, clause_.words, clause_.start_q8};
  const bool behind = !error && clause_.start_q8 < static_cast<std::int64_t>(now()) * 256;
  clause_ = {};
  // Its first clause behind the engine's head (speech_lead): the clauses
  // that would start within the lip window of now go with it, in the same
  // feed (the engine takes them after it, before it marks the ticks behind
  // the head again); placed in a later round they would wait for that
  // window, a longer pause than the clause's own (0.13 s more after a
  // short first clause).
  while (behind && clauses_ && speech_end_q8_ < static_cast<std::int64_t>(now() - 1) * 256 + lip_radius_q8_)
    place_clause(true);
  return error;
}

// One clause as a PHONEME of its text (the say's voice and rate), with the
// say's emotion over it and 0.5 s after it: a later clause's display starts
// inside the one before it and so continues it (paper §5.2).
std::optional<RequestError> Session::say_clause(const Request& r, const SayClause& clause) {
  std::string tag = "<PHONEME time=\"0\" text=\"" + xml_escaped(clause.text) + "\"";
  if (const auto v = r.body.find("voice"); v != r.body.end()) tag += " voice=\"" + xml_escaped(v->get<std::string>()) + "\"";
  if (const auto v = r.body.find("rate"); v != r.body.end()) tag += " rate=\"" + std::to_string(v->get<int>()) + "\"";
  tag += "/>";
  script::Script s;
  Tick base = 0;
  if (auto e = compose(r, tag, column_of_field(r.line, "text") + clause.column, s, base)) return e;
  if (const auto emotion = r.body.find("emotion"); emotion != r.body.end()) {
    // Speech placed behind the engine's head (speech_lead): the display from
    // the placement on, the first head the session may still place at. An
    // emotion activates muscles that conflict (a smile's zygomatic), so it
    // needs the lookahead (EngineCore::late_admissible); at the placement it
    // is admitted in time, after the speech that blocks it, and the frames
    // are those of the same items placed in time (engine.LateSpeech.*). It
    // ends where it would have: 0.5 s after the speech.
    const Tick lead = std::clamp<Tick>(now() - base, 0, s.last_tick);
    std::string display = "<EMOTIONDISPLAY time=\"0\" duration=\"" +
                          number_text(seconds(s.last_tick - lead, s.config.tick_hz) + 0.5) + "\"";
    for (const auto& [name, value] : emotion->items()) {
      if (!value.is_number())
        return error_at(r, column_of_field(r.line, "emotion"), "emotion intensities are numbers in [0, 1]");
      display += " " + xml_escaped(name) + "=\"" + number_text(value.get<double>()) + "\"";
    }
    display += "/>";
    script::ParseResult parsed = script::parse_script("emotion", display, options_.engine.tick_hz);
    if (!parsed.errors.empty())
      return error_at(r, column_of_field(r.line, "emotion"), parsed.errors.front().message);
    for (script::SourcedMovement& m : parsed.script.movements) {
      m.spec.start += lead;
      m.spec.end += lead;
    }
    script::merge_movements(s, parsed.script.movements);
    s.last_tick = std::max(s.last_tick, parsed.script.last_tick + lead);
  }
  return commit(r, s, base);
}

void Session::next_clause(const NowFn& now) {
  if (!clauses_) return;
  clock_ = &now;
  placed_ = kNotPlaced;
  place_clause(false);
  if (record_clause_) record_clause_(this->now());
  clock_ = nullptr;
}

// The waiting say's next clause, placed at now() (with_opener: in the same
// round as its first clause, which went behind the head).
void Session::place_clause(bool with_opener) {
  words_.clear();
  WaitingSay& w = *clauses_;
  const Request r = w.request;
  clause_ = {};
  clause_.later = clause_.several = true;
  clause_.with_opener = with_opener;
  clause_.first_word = w.words;
  clause_.say_start_q8 = w.start_q8;
  if (std::optional<RequestError> e = say_clause(r, w.clauses[w.next])) {
    // What is left of the say is not spoken; its end stays where it was.
    Json event = make_event("error", e->id);
    event["request"] = e->number;
    event["message"] = e->text();
    emit_(event, e->number);
    const Tick end = open_.count(static_cast<std::uint32_t>(r.number)) ? open_[static_cast<std::uint32_t>(r.number)].end : this->now();
    clauses_.reset();
    extend(r, end);
  } else {
    w.words += clause_.words;
    if (++w.next == w.clauses.size()) clauses_.reset();
  }
  clause_ = {};
}

// A request that comes while a say's clauses wait: they go first, each
// with its own now (recorded: a replay places them before the request),
// and the request asks for its own now after them.
void Session::place_waiting_clauses() {
  const NowFn* clock = clock_;
  while (clauses_) next_clause(*clock);
  clock_ = clock;
  placed_ = kNotPlaced;
}

// A later clause's end is the say's: its ended event moves there (after=
// and the say's "busy" follow), no other event of its own.
void Session::extend(const Request& r, Tick end) {
  const auto tag = static_cast<std::uint32_t>(r.number);
  for (auto it = scheduled_.begin(); it != scheduled_.end();) {
    if (it->second.tag == tag && it->second.event["event"] == "ended") it = scheduled_.erase(it);
    else ++it;
  }
  Json ended = make_event("ended", r.id);
  ended["tick"] = end;
  schedule(end, std::move(ended), tag);
  open_[tag] = {tag, end, r.id};
  if (!r.id.is_null())
    if (const auto known = ids_.find(detail::id_key(r.id)); known != ids_.end() && known->second.tag == tag)
      known->second.end = end;
}

}  // namespace mien::live
