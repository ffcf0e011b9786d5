// Praat TextGrid reader (long and short text formats).
//
// Both formats hold the same sequence of values (strings, numbers, <flags>);
// the long one puts labels in front of them ("xmin = 0", "item [1]:",
// "intervals: size = 3"). The reader walks the values in order and, in the
// long format, skips the labels: a token after "=" is always a value, so a
// malformed number is reported rather than skipped.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "mien/text.hpp"
#include "mien/speech/textgrid.hpp"
#include "file_io.hpp"
#include "textgrid_tokens.hpp"

namespace mien::speech {

namespace {

using namespace textgrid_detail;  // Token, Reader, err (textgrid_tokens.hpp)

struct RawInterval {
  double xmin, xmax;
  std::string text;
  Token at;       // the interval's xmin
  Token text_at;  // its text (the opening quote)
};

struct RawTier {
  std::string name;
  Token at;  // its name
  bool interval = false;
  std::vector<RawInterval> intervals;
};

std::string lower(std::string_view s) { return ascii_lower(s); }

// File type = "ooTextFile", Object class = "TextGrid"; then whether the file
// is in the long format (a label before xmin) or the short one.
Expected<void> read_header(Reader& rd) {
  Expected<Token> ft = rd.value("File type");
  if (!ft) return err(1, "not a Praat TextGrid (expected File type = \"ooTextFile\")", 1);
  if (ft->kind != Tok::string || (ft->text != "ooTextFile" && ft->text != "ooTextFile short")) {
    if (ft->kind == Tok::string && ft->text == "ooBinaryFile") {
      return err(*ft, "binary TextGrid is not supported; save it as a text file in Praat");
    }
    return err(*ft, "not a Praat TextGrid (expected File type = \"ooTextFile\")");
  }
  Expected<Token> oc = rd.value("Object class");
  if (!oc) return oc.error();
  if (oc->kind != Tok::string || oc->text != "TextGrid") {
    return err(*oc, "not a TextGrid (Object class = \"" + oc->text + "\")");
  }
  Lexer probe = rd.lexer();
  Expected<Token> t = probe.next();
  double ignored = 0.0;
  rd.set_long(t && t->kind == Tok::word && !parse_number(t->text, ignored));
  return {};
}

// The intervals of an IntervalTier, after its name and extent.
Expected<void> read_intervals(Reader& rd, RawTier& tier) {
  tier.interval = true;
  Expected<std::size_t> m = rd.count("the number of intervals");
  if (!m) return m.error();
  tier.intervals.reserve(std::min<std::size_t>(*m, 100000));
  for (std::size_t j = 0; j < *m; ++j) {
    RawInterval iv{};
    Expected<double> a = rd.number("interval xmin", &iv.at);
    if (!a) return a.error();
    Expected<double> b = rd.number("interval xmax");
    if (!b) return b.error();
    Expected<Token> t = rd.string("interval text");
    if (!t) return t.error();
    iv.xmin = *a;
    iv.xmax = *b;
    iv.text = t->text;
    iv.text_at = *t;
    // Every interval tier, not only the phones: the words drive the
    // conversational signals, and a reversed word is a broken file too.
    if (iv.xmax < iv.xmin)
      return err(iv.at, "interval ends (xmax = " + std::to_string(iv.xmax) + ") before it starts (xmin = " +
                            std::to_string(iv.xmin) + "); swap them");
    if (!tier.intervals.empty() && iv.xmin < tier.intervals.back().xmax - 1e-9)
      return err(iv.at, "interval starts at " + std::to_string(iv.xmin) + ", before the previous one ends (" +
                            std::to_string(tier.intervals.back().xmax) + "); intervals of a tier follow each other");
    tier.intervals.push_back(std::move(iv));
  }
  return {};
}

// The points of a TextTier: read and dropped (no phone tier has points).
Expected<void> skip_points(Reader& rd) {
  Expected<std::size_t> m = rd.count("the number of points");
  if (!m) return m.error();
  for (std::size_t j = 0; j < *m; ++j) {
    if (Expected<double> r = rd.number("point time"); !r) return r.error();
    if (Expected<Token> r = rd.string("point mark"); !r) return r.error();
  }
  return {};
}

Expected<RawTier> read_tier(Reader& rd) {
  RawTier tier;
  Expected<Token> cls = rd.string("tier class");
  if (!cls) return cls.error();
  Expected<Token> name = rd.string("tier name");
  if (!name) return name.error();
  tier.name = name->text;
  tier.at = *name;
  if (Expected<double> r = rd.number("tier xmin"); !r) return r.error();
  if (Expected<double> r = rd.number("tier xmax"); !r) return r.error();
  if (cls->text == "IntervalTier") {
    if (Expected<void> r = read_intervals(rd, tier); !r) return r.error();
  } else if (cls->text == "TextTier") {
    if (Expected<void> r = skip_points(rd); !r) return r.error();
  } else {
    return err(*cls, "unknown tier class \"" + cls->text + "\"");
  }
  return tier;
}

// After the header: xmin, xmax, the tiers, and nothing after the last tier
// (which would mean a "size =" count smaller than what the file lists, the
// rest dropped without a word). size_at: where a missing phone tier is
// reported (the tier count, or the <absent> flag).
Expected<std::vector<RawTier>> read_tiers(Reader& rd, TextGridPhones& out, Token& size_at) {
  Expected<double> xmin = rd.number("xmin");
  if (!xmin) return xmin.error();
  Expected<double> xmax = rd.number("xmax");
  if (!xmax) return xmax.error();
  out.xmin = *xmin;
  out.xmax = *xmax;
  Expected<Token> tiers_flag = rd.flag("<exists> or <absent>");
  if (!tiers_flag) return tiers_flag.error();
  std::vector<RawTier> tiers;
  size_at = *tiers_flag;
  if (tiers_flag->text == "<exists>") {
    Expected<std::size_t> n = rd.count("the number of tiers");
    if (!n) return n.error();
    size_at = rd.last_token();
    for (std::size_t k = 0; k < *n; ++k) {
      Expected<RawTier> tier = read_tier(rd);
      if (!tier) return tier.error();
      tiers.push_back(std::move(*tier));
    }
  } else if (tiers_flag->text != "<absent>") {
    return err(*tiers_flag, "expected <exists> or <absent>, got '" + tiers_flag->text + "'");
  }
  if (Expected<Token> rest = rd.lexer().next(); !rest) {
    return rest.error();
  } else if (rest->kind != Tok::end) {
    return err(*rest, "more in the file after the last tier: a \"size =\" (of the tiers or of a tier's intervals) "
                      "is smaller than what the file lists; correct the count");
  }
  return tiers;
}

// The phone tier: the one asked for, else "phones", else one whose name contains "phone".
Expected<const RawTier*> choose_phone_tier(const std::vector<RawTier>& tiers, const TextGridOptions& options,
                                           const Token& size_at) {
  std::string names;
  for (const RawTier& t : tiers) names += (names.empty() ? "\"" : ", \"") + t.name + "\"";
  if (names.empty()) names = "none";
  const RawTier* chosen = nullptr;
  if (!options.tier.empty()) {
    for (const RawTier& t : tiers)
      if (t.name == options.tier) chosen = &t;
    if (chosen == nullptr || !chosen->interval) {
      Diagnostic e = err(0, (chosen == nullptr ? "no tier named \"" : "tier \"") + options.tier +
                                (chosen == nullptr ? "\"" : "\" is a point tier, not an IntervalTier") +
                                " in this TextGrid; its tiers: " + names);
      e.in_request = true;
      return e;
    }
  }
  for (const RawTier& t : tiers) {
    if (chosen == nullptr && t.interval && lower(t.name) == "phones") chosen = &t;
  }
  for (const RawTier& t : tiers) {
    if (chosen == nullptr && t.interval && lower(t.name).find("phone") != std::string::npos) chosen = &t;
  }
  if (chosen == nullptr) {
    return err(size_at, "no phone tier (an IntervalTier named \"phones\" or containing \"phone\"; or name it with "
                        "tier= on the PHONEME); tiers: " + names);
  }
  return chosen;
}

// The words, for conversational signals: "words", else a tier containing "word".
std::vector<TextGridWord> words_of(const std::vector<RawTier>& tiers, const RawTier* chosen) {
  const RawTier* words = nullptr;
  for (const RawTier& t : tiers)
    if (words == nullptr && &t != chosen && t.interval && lower(t.name) == "words") words = &t;
  for (const RawTier& t : tiers)
    if (words == nullptr && &t != chosen && t.interval && lower(t.name).find("word") != std::string::npos) words = &t;
  std::vector<TextGridWord> out;
  if (words != nullptr)
    for (const RawInterval& iv : words->intervals)
      if (!iv.text.empty() && iv.xmax > iv.xmin) out.push_back({iv.xmin, iv.xmax, iv.text});
  return out;
}

// The phone tier's segments, consecutive pauses merged.
class PhoneSegments {
 public:
  explicit PhoneSegments(std::vector<Segment>& out) : out_(out) {}
  void push(double a, double b, std::string phoneme, std::string ipa, const PhoneVisemes& v) {
    if (v.kind == PhoneKind::pause && !out_.empty() && kinds_.back() == PhoneKind::pause) {
      out_.back().end_s = b;
      return;
    }
    Segment s;
    s.start_s = a;
    s.end_s = b;
    s.phoneme = std::move(phoneme);
    s.ipa = std::move(ipa);
    s.viseme = v.kind == PhoneKind::pause ? Viseme::sil : v.first;
    s.second_half = v.second;
    s.reduced = v.reduced;
    out_.push_back(std::move(s));
    kinds_.push_back(v.kind);
  }
  void resolve() { resolve_neighbours(out_, kinds_); }

 private:
  std::vector<Segment>& out_;
  std::vector<PhoneKind> kinds_;
};

// ARPAbet tiers (MFA's english_us_arpa) write upper case and stress digits
// (AA1, B); IPA tiers (english_mfa, spanish_mfa, ...) neither.
bool is_arpabet_tier(const RawTier& tier) {
  return std::any_of(tier.intervals.begin(), tier.intervals.end(), [](const RawInterval& iv) {
    const std::string l(trim(iv.text));
    const bool upper = std::any_of(l.begin(), l.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    return upper || (!l.empty() && l.back() >= '0' && l.back() <= '2');
  });
}

// One non-empty phone label as a segment: ARPAbet or IPA.
Expected<void> push_label(const RawInterval& iv, const std::string& label, bool arpabet_tier, PhoneSegments& seg) {
  const bool has_upper = std::any_of(label.begin(), label.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
  // An IPA tier reads its labels as IPA first: lower-case "y", "ow", "r" are
  // IPA (a rounded vowel, a diphthong, a trill) in MFA's IPA models, not
  // ARPAbet's Y OW R. Pause labels are the same in both.
  const ArpabetInfo* a = find_arpabet(label);
  const bool pause_label = a != nullptr && (a->visemes.kind == PhoneKind::pause || lower(label) == "spn");
  const PhoneVisemes ipa = has_upper ? PhoneVisemes{} : visemes_for_ipa(label);
  if (a != nullptr && (arpabet_tier || pause_label || ipa.kind == PhoneKind::unknown)) {
    const bool p = a->visemes.kind == PhoneKind::pause;
    seg.push(iv.xmin, iv.xmax, p ? "_" : std::string(a->mnemonic), p ? "_" : std::string(a->ipa), a->visemes);
    return {};
  }
  if (ipa.kind == PhoneKind::unknown) {
    return err(iv.text_at, "unknown phone label \"" + label +
                               "\" (expected ARPAbet such as AA1 IY0, IPA such as tʃ aː d̪, or sil sp spn)");
  }
  seg.push(iv.xmin, iv.xmax, ipa.kind == PhoneKind::pause ? "_" : "", label, ipa);
  return {};
}

// The chosen tier's intervals (in order: checked as the tiers were read) as
// segments; empty intervals dropped, gaps and empty labels silence.
Expected<void> phone_segments(const RawTier& chosen, std::vector<Segment>& out) {
  PhoneSegments seg(out);
  const PhoneVisemes pause{PhoneKind::pause, Viseme::sil, std::nullopt, false};
  const bool arpabet_tier = is_arpabet_tier(chosen);
  constexpr double kEps = 1e-9;
  double prev_end = chosen.intervals.empty() ? 0.0 : chosen.intervals.front().xmin;
  for (const RawInterval& iv : chosen.intervals) {
    if (iv.xmax - iv.xmin <= kEps) continue;  // empty interval
    if (iv.xmin > prev_end + kEps) seg.push(prev_end, iv.xmin, "_", "_", pause);  // a gap is silence
    const std::string label(trim(iv.text));
    if (label.empty()) {
      seg.push(iv.xmin, iv.xmax, "_", "_", pause);
    } else if (Expected<void> r = push_label(iv, label, arpabet_tier, seg); !r) {
      return r.error();
    }
    prev_end = iv.xmax;
  }
  seg.resolve();
  return {};
}

Expected<TextGridPhones> parse_utf8(std::string_view text, const TextGridOptions& options) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    return err(1, "not a Praat TextGrid: the file is empty; export the alignment again (Praat: Save as text file)", 1);
  Reader rd(text);
  if (Expected<void> r = read_header(rd); !r) return r.error();
  TextGridPhones out;
  Token size_at;
  Expected<std::vector<RawTier>> tiers = read_tiers(rd, out, size_at);
  if (!tiers) return tiers.error();
  Expected<const RawTier*> chosen = choose_phone_tier(*tiers, options, size_at);
  if (!chosen) return chosen.error();
  out.tier_name = (*chosen)->name;
  out.words = words_of(*tiers, *chosen);
  if (Expected<void> r = phone_segments(**chosen, out.segments); !r) return r.error();
  return out;
}

}  // namespace

Expected<TextGridPhones> parse_textgrid(std::string_view text, const TextGridOptions& options) {
  if (text.size() >= 2) {
    const auto b0 = static_cast<unsigned char>(text[0]);
    const auto b1 = static_cast<unsigned char>(text[1]);
    if ((b0 == 0xFF && b1 == 0xFE) || (b0 == 0xFE && b1 == 0xFF)) {
      const std::string utf8 = from_utf16(text, b0 == 0xFE);
      return parse_utf8(utf8, options);
    }
  }
  // ASCII as UTF-16 without a byte-order mark: a NUL beside each character.
  if (text.size() >= 4 && (text[0] == '\0') != (text[1] == '\0') && (text[2] == '\0') != (text[3] == '\0')) {
    return err(1, "this TextGrid is UTF-16 without a byte-order mark; save it as UTF-8, or as UTF-16 with a BOM "
                  "(as Praat does)", 1);
  }
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text.remove_prefix(3);
  }
  return parse_utf8(text, options);
}

Expected<TextGridPhones> read_textgrid(const std::string& path, const TextGridOptions& options) {
  std::string text, why;
  if (!detail::read_whole_file(path, text, why)) return err(0, path + ": " + why);
  return parse_textgrid(text, options);
}

}  // namespace mien::speech
