#include "script_generator.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

#include "mien/engine/lips.hpp"
#include "mien/engine/params.hpp"
#include "mien/engine/rng.hpp"

namespace mien::soak {
namespace {

// Every time is a whole number of ticks at 100 Hz, written as seconds with
// two decimals: exact, no rounding at the front-end.
constexpr int kHz = 100;
// Onsets and offsets of movements that touch a lip parameter are at least
// this long (ticks): the fastest such curve then moves 2·(1 − 2^(−1/10)) =
// 0.134 a tick, inside the lips' 0.2 (tests/firmware/host/compose/corrections_test.cpp).
constexpr int kLipRiseTicks = 10;

class Draw {
 public:
  Draw(std::uint64_t seed, std::uint64_t stream) : rng_(seed, stream) {}
  // Uniform in [lo, hi] (lo <= hi).
  int range(int lo, int hi) { return lo + static_cast<int>(rng_.below(static_cast<std::uint32_t>(hi - lo + 1))); }
  bool chance(int percent) { return range(1, 100) <= percent; }
  template <class T, std::size_t N>
  const T& pick(const std::array<T, N>& a) { return a[static_cast<std::size_t>(range(0, static_cast<int>(N) - 1))]; }
  std::uint64_t bits64() {  // high word first, in statements of their own (operand order is unspecified)
    const std::uint64_t high = rng_.next();
    return (high << 32) | rng_.next();
  }

 private:
  Pcg32 rng_;
};

std::string seconds(int ticks) {
  char b[32];
  std::snprintf(b, sizeof b, "%d.%02d", ticks / kHz, ticks % kHz);
  return b;
}

std::string level(int hundredths) {  // -100..100 -> "-1.00".."1.00"
  char b[16];
  const int a = hundredths < 0 ? -hundredths : hundredths;
  std::snprintf(b, sizeof b, "%s%d.%02d", hundredths < 0 ? "-" : "", a / 100, a % 100);
  return b;
}

std::string ms_seconds(int ms) {  // TextGrid times
  char b[32];
  std::snprintf(b, sizeof b, "%d.%03d", ms / 1000, ms % 1000);
  return b;
}

// One channel's scripted events, keeping paper §5.2's order (each starts in
// a later tick and ends in a later tick than the one before) and at most
// two under way at once (the engine holds five per channel; the generators
// and the automatic signals keep clear of scripted movements).
class Lane {
 public:
  explicit Lane(int chunk_end) : chunk_end_(chunk_end) {}
  // Places an event of min_len..max_len ticks; overlapping the previous one
  // (when both allow it) with the given chance, else after a gap of up to
  // max_gap ticks. false: no room left in the chunk.
  bool place(Draw& d, int min_len, int max_len, int max_gap, bool overlappable, int overlap_percent, int& start,
             int& end) {
    const bool overlap = overlappable && last_overlappable_ && d.chance(overlap_percent);
    if (overlap) {
      const int lo = std::max(last_start_ + 5, before_last_end_);
      const int hi = last_end_ - 1;
      if (lo > hi) return place_after(d, min_len, max_len, max_gap, overlappable, start, end);
      start = d.range(lo, hi);
      const int end_lo = std::max(last_end_ + 5, start + min_len);
      end = d.range(end_lo, std::max(end_lo, start + max_len));
      return commit(start, end, overlappable);
    }
    return place_after(d, min_len, max_len, max_gap, overlappable, start, end);
  }

 private:
  bool place_after(Draw& d, int min_len, int max_len, int max_gap, bool overlappable, int& start, int& end) {
    start = std::max(0, last_end_) + d.range(0, max_gap);
    end = start + d.range(min_len, max_len);
    return commit(start, end, overlappable);
  }
  bool commit(int start, int end, bool overlappable) {
    if (end > chunk_end_) return false;
    before_last_end_ = last_end_;
    last_start_ = start;
    last_end_ = end;
    last_overlappable_ = overlappable;
    return true;
  }

  int chunk_end_;
  int last_start_ = -1000, last_end_ = 0, before_last_end_ = 0;
  bool last_overlappable_ = false;
};

bool is_lip_param(std::size_t p) {
  for (const std::uint64_t m : kLipParamMask)
    if (((m >> p) & 1u) != 0) return true;
  return false;
}

// Parameter pools: each is drawn from often, so conflicts (paper Table 2)
// between channels are frequent.
constexpr std::array<Param, 14> kMouth = {
    Param::zygomatic_major_l, Param::zygomatic_major_r, Param::zygomatic_minor_l, Param::triangularis_l,
    Param::triangularis_r,    Param::risorius_l,        Param::mentalis_l,        Param::orbicularis_oris_funneler,
    Param::orbicularis_oris_pressor, Param::levator_labii_superioris_l, Param::levator_labii_nasi_r,
    Param::depressor_labii_l, Param::masseter,          Param::zygomatic_minor_r};
constexpr std::array<Param, 8> kUpperFace = {
    Param::frontalis_medialis_l, Param::frontalis_lateralis_r, Param::corrugator_supercilii_l,
    Param::levator_palpebrae_superioris_l, Param::levator_palpebrae_superioris_r,
    Param::orbicularis_oculi_palpebralis_l, Param::orbicularis_oculi_orbitalis_r, Param::levator_labii_nasi_l};
constexpr std::array<Param, 4> kEyelids = {Param::levator_palpebrae_superioris_l, Param::levator_palpebrae_superioris_r,
                                           Param::orbicularis_oculi_palpebralis_l,
                                           Param::orbicularis_oculi_palpebralis_r};
constexpr std::array<Param, 5> kAngles = {Param::eye_yaw, Param::eye_pitch, Param::head_pitch, Param::head_yaw,
                                          Param::head_roll};

struct Attributes {
  std::string text;
  bool touches_lips = false;
};

// Up to `count` distinct parameters with random targets.
Attributes targets(Draw& d, int count, int pool_bias) {
  std::array<bool, kParamCount> used{};
  Attributes a;
  for (int i = 0; i < count; ++i) {
    Param p;
    const int r = d.range(1, 100);
    if (r <= pool_bias) p = d.pick(kMouth);
    else if (r <= pool_bias + 20) p = d.pick(kUpperFace);
    else if (r <= pool_bias + 30) p = d.pick(kAngles);
    else p = static_cast<Param>(d.range(0, static_cast<int>(kParamCount) - 1));
    const std::size_t q = index(p);
    if (used[q]) continue;
    used[q] = true;
    a.touches_lips = a.touches_lips || is_lip_param(q);
    const int v = is_signed(q) ? d.range(-100, 100) : (d.chance(20) ? 100 : d.range(0, 100));
    a.text += ' ';
    a.text += kParamInfo[q].name;
    a.text += "=\"" + level(v) + '"';
  }
  return a;
}

// onset= / offset= for an event of len ticks, or nothing (the defaults: 0.3 s
// or a third of a shorter movement). Lip curves keep kLipRiseTicks.
std::string rise_and_release(Draw& d, int len, int min_ticks) {
  if (d.chance(35) || len < 2 * min_ticks) return {};
  const int onset = d.range(min_ticks, len / 2);
  const int offset = d.range(min_ticks, len - onset);
  return " onset=\"" + seconds(onset) + "\" offset=\"" + seconds(offset) + '"';
}

std::string timing(int start, int end) {
  return " time=\"" + seconds(start) + "\" duration=\"" + seconds(end - start) + '"';
}

std::string channel_movement(Draw& d, Channel c, int start, int end, int pool_bias, int max_params) {
  const Attributes a = targets(d, d.range(1, max_params), pool_bias);
  const int min_rise = a.touches_lips ? kLipRiseTicks : (c == Channel::gaze ? 3 : 5);
  return std::string("<MOVEMENT channel=\"") + kChannelNames[index(c)] + '"' + timing(start, end) +
         rise_and_release(d, end - start, min_rise) + a.text + "/>\n";
}

void emotion_lane(Draw& d, int chunk_end, int max_gap, std::string& out) {
  static constexpr std::array<const char*, 6> kEmotions = {"Happiness", "Sadness", "Surprise",
                                                           "Fear",      "Anger",   "Disgust"};
  Lane lane(chunk_end);
  for (int start = 0, end = 0; lane.place(d, 50, 800, max_gap, true, 45, start, end);) {
    if (d.chance(50)) {
      out += "<EMOTIONDISPLAY" + timing(start, end) + rise_and_release(d, end - start, kLipRiseTicks);
      std::array<bool, 6> used{};
      for (int i = d.range(1, 3); i > 0; --i) {
        const auto e = static_cast<std::size_t>(d.range(0, 5));
        if (used[e]) continue;
        used[e] = true;
        out += std::string(" ") + kEmotions[e] + "=\"" + level(d.range(10, 100)) + '"';
      }
      out += "/>\n";
    } else {
      out += channel_movement(d, Channel::emotion, start, end, 60, 6);
    }
  }
}

void manipulator_lane(Draw& d, int chunk_end, int max_gap, std::string& out) {
  Lane lane(chunk_end);
  for (;;) {
    const bool blink = d.chance(45);
    int start = 0, end = 0;
    if (!lane.place(d, 15, blink ? 100 : 300, max_gap * 2, true, 30, start, end)) break;
    if (blink && end - start > 100) {  // a BLINK lasts at most 1 s; the overlap may have drawn it longer
      if (!lane.place(d, 15, 100, max_gap * 2, false, 0, start, end)) break;
    }
    if (blink) {
      out += "<BLINK time=\"" + seconds(start) + "\" duration=\"" + seconds(end - start) + "\"/>\n";
    } else {
      std::string m = "<MOVEMENT channel=\"manipulator\"" + timing(start, end) + rise_and_release(d, end - start, 5);
      std::array<bool, 4> used{};
      for (int i = d.range(1, 3); i > 0; --i) {
        const auto k = static_cast<std::size_t>(d.range(0, 3));
        if (used[k]) continue;
        used[k] = true;
        m += std::string(" ") + kParamInfo[index(kEyelids[k])].name + "=\"" + level(d.range(20, 100)) + '"';
      }
      out += m + "/>\n";
    }
  }
}

void conversational_lane(Draw& d, int chunk_end, int max_gap, std::string& out) {
  static constexpr std::array<const char*, 4> kSimple = {"brow_raise", "brow_frown", "wink_l", "wink_r"};
  static constexpr std::array<const char*, 2> kChained = {"nod", "shake"};
  Lane lane(chunk_end);
  for (;;) {
    const int kind = d.range(1, 100);
    const bool chained = kind > 70;  // nod, shake: chains of movements, never overlapped
    int start = 0, end = 0;
    if (!lane.place(d, 40, 250, max_gap * 2, !chained, 35, start, end)) break;
    if (kind <= 45) {
      out += std::string("<CONVSIGNAL") + timing(start, end) + " type=\"" + d.pick(kSimple) + "\" intensity=\"" +
             level(d.range(20, 100)) + "\"/>\n";
    } else if (chained) {
      out += std::string("<CONVSIGNAL") + timing(start, end) + " type=\"" + d.pick(kChained) + "\" intensity=\"" +
             level(d.range(20, 100)) + "\"/>\n";
    } else {
      out += channel_movement(d, Channel::conversational, start, end, 30, 4);
    }
  }
}

void gaze_lane(Draw& d, int chunk_end, int max_gap, std::string& out) {
  Lane lane(chunk_end);
  for (int start = 0, end = 0; lane.place(d, 30, 400, max_gap * 3, true, 40, start, end);) {
    if (d.chance(70)) {
      std::string g = "<GAZE" + timing(start, end);
      const int axes = d.range(1, 3);  // 1 yaw, 2 pitch, 3 both
      if (axes != 2) g += " yaw=\"" + level(d.range(-100, 100)) + '"';
      if (axes != 1) g += " pitch=\"" + level(d.range(-100, 100)) + '"';
      out += g + rise_and_release(d, end - start, 3) + "/>\n";
    } else {
      out += channel_movement(d, Channel::gaze, start, end, 20, 3);
    }
  }
}

void head_lane(Draw& d, int chunk_end, int max_gap, std::string& out) {
  static constexpr std::array<const char*, 3> kLexemes = {"nod", "shake", "tilt"};
  Lane lane(chunk_end);
  for (;;) {
    const bool lexeme = d.chance(40);
    const int repeat = lexeme ? d.range(1, 3) : 1;
    int start = 0, end = 0;
    if (!lane.place(d, 50 * repeat, 200 * repeat, max_gap * 3, !lexeme, 40, start, end)) break;
    if (lexeme) {
      out += std::string("<HEAD type=\"") + d.pick(kLexemes) + '"' + timing(start, end) + " intensity=\"" +
             level(d.range(20, 100)) + "\" repeat=\"" + std::to_string(repeat) + "\"/>\n";
    } else {
      std::string h = "<HEAD" + timing(start, end);
      const int axes = d.range(1, 7);  // bit 0 pitch, 1 yaw, 2 roll
      if ((axes & 1) != 0) h += " pitch=\"" + level(d.range(-100, 100)) + '"';
      if ((axes & 2) != 0) h += " yaw=\"" + level(d.range(-100, 100)) + '"';
      if ((axes & 4) != 0) h += " roll=\"" + level(d.range(-100, 100)) + '"';
      out += h + rise_and_release(d, end - start, 5) + "/>\n";
    }
  }
}

// Explicit movements on the speech channel (they concatenate among
// themselves and combine with the lip blend by max, paper-notes §4).
void speech_movement_lane(Draw& d, int chunk_end, std::string& out) {
  static constexpr std::array<Param, 5> kLips = {Param::orbicularis_oris_funneler, Param::orbicularis_oris_pressor,
                                                 Param::masseter, Param::levator_labii_superioris_r,
                                                 Param::zygomatic_major_l};
  Lane lane(chunk_end);
  for (int start = 0, end = 0; lane.place(d, 30, 300, 1500, true, 30, start, end);) {
    const Param p = d.pick(kLips);
    out += "<MOVEMENT channel=\"speech\"" + timing(start, end) + rise_and_release(d, end - start, kLipRiseTicks) + ' ' +
           kParamInfo[index(p)].name + "=\"" + level(d.range(10, 100)) + "\"/>\n";
  }
}

// espeak-ng English mnemonics (firmware/host/speech/src/viseme.cpp).
constexpr std::array<const char*, 40> kMnemonics = {
    "I", "i:", "E", "a", "A:", "V", "O:", "U", "u:", "@", "eI", "aI", "OI", "oU", "aU", "3:", "p", "b", "m", "f",
    "v", "T", "D", "t", "d", "k", "g", "N", "tS", "dZ", "S", "Z", "s", "z", "n", "l", "r", "w", "j", "h"};
// ARPAbet with stress digits, as MFA writes them.
constexpr std::array<const char*, 40> kArpabet = {
    "AA1", "AE1", "AH0", "AO1", "AW1", "AY1", "EH1", "ER0", "EY1", "IH0", "IY1", "OW1", "OY1", "UH1",
    "UW1", "B",   "CH",  "D",   "DH",  "F",   "G",   "HH",  "JH",  "K",   "L",   "M",   "N",   "NG",
    "P",   "R",   "S",   "SH",  "T",   "TH",  "V",   "W",   "Y",   "Z",   "ZH",  "AH1"};
constexpr std::array<const char*, 16> kWords = {"oh",    "really", "I",    "like", "it",   "very",  "much", "bob",
                                                "maybe", "hello",  "there", "wow", "yes", "never", "mind", "so"};
constexpr std::array<const char*, 6> kPunctuation = {"", "", ",", ".", "?", "!"};

// A phones= utterance; returns its length in ms.
int phones_utterance(Draw& d, std::string& attr) {
  int ms = 0;
  for (int i = d.range(3, 40); i > 0; --i) {
    int len = d.range(40, 250);
    if (i > 1 && d.chance(8)) {
      attr += "_:" + std::to_string(len) + ' ';
    } else {
      attr += std::string(d.pick(kMnemonics)) + ':' + std::to_string(len) + ' ';
    }
    ms += len;
  }
  attr.pop_back();
  return ms;
}

struct Interval {
  int from_ms, to_ms;
  std::string label;
};

std::string tier(int number, const char* name, const std::vector<Interval>& intervals, int total_ms) {
  std::string t = "    item [" + std::to_string(number) + std::string("]:\n        class = \"IntervalTier\"\n        name = \"") + name +
                  "\"\n        xmin = 0\n        xmax = " + ms_seconds(total_ms) +
                  "\n        intervals: size = " + std::to_string(intervals.size()) + '\n';
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    t += "        intervals [" + std::to_string(i + 1) + "]:\n            xmin = " + ms_seconds(intervals[i].from_ms) +
         "\n            xmax = " + ms_seconds(intervals[i].to_ms) + "\n            text = \"" + intervals[i].label +
         "\"\n";
  }
  return t;
}

// A TextGrid with a word tier (punctuation in the labels: the automatic
// signals) and a phone tier; returns its length in ms.
int textgrid_utterance(Draw& d, std::string& content) {
  std::vector<Interval> words, phones;
  int t = 0;
  const auto pause = [&](int len) {
    words.push_back({t, t + len, ""});
    phones.push_back({t, t + len, ""});
    t += len;
  };
  pause(d.range(20, 120));
  for (int w = d.range(1, 8); w > 0; --w) {
    const int from = t;
    for (int i = d.range(2, 5); i > 0; --i) {
      const int len = d.range(40, 200);
      phones.push_back({t, t + len, d.pick(kArpabet)});
      t += len;
    }
    words.push_back({from, t, std::string(d.pick(kWords)) + d.pick(kPunctuation)});
    if (w > 1 && d.chance(30)) pause(d.range(50, 400));
  }
  pause(d.range(20, 120));
  content = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = " + ms_seconds(t) +
            "\ntiers? <exists>\nsize = 2\nitem []:\n" + tier(1, "words", words, t) + tier(2, "phones", phones, t);
  return t;
}

void speech_lane(Draw& d, const GeneratorOptions& o, const std::string& stem, int chunk_end, GeneratedChunk& out) {
  // One chunk in five speaks from time 0, where the utterance's lead-in
  // silence is cut and the lips must still ramp from rest
  // (docs/reliability.md, "Soak": seed 4 chunk 66).
  int at = d.chance(20) ? 0 : d.range(1, 200);
  for (int u = 0;; ++u) {
    const int kind = d.range(1, 100);
    std::string tag;
    int ms = 0;
    if (o.espeak && kind > 85) {
      std::string text;
      const int n = d.range(1, 10);
      for (int i = 0; i < n; ++i) text += std::string(i == 0 ? "" : " ") + d.pick(kWords) + d.pick(kPunctuation);
      tag = "<PHONEME time=\"" + seconds(at) + "\" text=\"" + text + "\" rate=\"160\"/>\n";
      ms = 500 + 600 * n;  // espeak-ng at 160 words a minute takes less than this
    } else if (o.textgrids && kind > 55) {
      GeneratedFile f;
      f.name = stem + "-u" + std::to_string(u) + ".TextGrid";
      ms = textgrid_utterance(d, f.content);
      tag = "<PHONEME time=\"" + seconds(at) + "\" textgrid=\"" + f.name + "\"/>\n";
      if (at + (ms + 9) / 10 + 20 > chunk_end) return;
      out.files.push_back(std::move(f));
    } else {
      std::string phones;
      ms = phones_utterance(d, phones);
      tag = "<PHONEME time=\"" + seconds(at) + "\" phones=\"" + phones + "\"/>\n";
    }
    const int end = at + (ms + 9) / 10;
    if (end + 20 > chunk_end) return;
    out.script += tag;
    at = end + d.range(20, d.chance(30) ? 80 : 600);  // gaps: short (coarticulating) or pauses
  }
}

}  // namespace

ScriptGenerator::ScriptGenerator(std::uint64_t run_seed, const GeneratorOptions& options)
    : seed_(run_seed),
      options_(options),
      priority_(kDefaultPriority),
      resolution_(run_seed % 3 == 0 ? Resolution::paper : Resolution::graded) {
  if (run_seed % 4 != 0) {
    Draw d(run_seed, 0x9e3779b97f4a7c15ULL);
    for (std::size_t i = kChannelCount - 1; i > 0; --i)
      std::swap(priority_[i], priority_[static_cast<std::size_t>(d.range(0, static_cast<int>(i)))]);
  }
}

GeneratedChunk ScriptGenerator::chunk(std::size_t index, const std::string& stem) const {
  Draw d(seed_, 2 * static_cast<std::uint64_t>(index) + 1);
  GeneratedChunk out;
  const int end = options_.chunk_ticks - 20;  // everything scripted ends by then
  // Busy chunks (every channel overlapping, short gaps) and calm ones.
  const int max_gap = d.chance(50) ? 40 : 300;
  std::string priority;
  for (const Channel c : priority_) priority += std::string(priority.empty() ? "" : ",") + kChannelNames[mien::index(c)];
  out.script = "<!-- soak chunk " + std::to_string(index) + " of seed " + std::to_string(seed_) + " -->\n";
  out.script += "<CONFIG seed=\"" + std::to_string(d.bits64()) + "\" priority=\"" + priority + "\" resolution=\"" +
                (resolution_ == Resolution::paper ? "paper" : "graded") + "\" random_blinks=\"on\" idle_motion=\"on\" auto_signals=\"on\"/>\n";
  speech_lane(d, options_, stem, end, out);
  speech_movement_lane(d, end, out.script);
  emotion_lane(d, end, max_gap, out.script);
  manipulator_lane(d, end, max_gap, out.script);
  conversational_lane(d, end, max_gap, out.script);
  gaze_lane(d, end, max_gap, out.script);
  head_lane(d, end, max_gap, out.script);
  // The chunk ends at chunk_ticks whatever was drawn: a gaze and a head
  // movement to 0 there (no effect but their length). The idle gaze and
  // head drift close their chains before scripted movements, so nothing
  // generated outlasts the chunk either (the generators otherwise let the
  // last drift end up to 5 s after the script's last tick).
  for (const char* c : {"gaze\" time=\"", "head\" time=\""})
    out.script += std::string("<MOVEMENT channel=\"") + c + seconds(options_.chunk_ticks - 10) +
                  "\" duration=\"0.10\" eye_yaw=\"0\"/>\n";
  return out;
}

}  // namespace mien::soak
