// <PHONEME time= text= [voice=] [rate=]/>, <PHONEME time= phones= [audio=]/>,
// <PHONEME time= textgrid= [tier=] [audio=]/> or <PHONEME time= rhubarb=
// [audio=]/>: one utterance each; the speech front-end (speech_plan.hpp)
// resolves it.
#include <cmath>
#include <string>

#include "mien/speech_rate.hpp"
#include "tags.hpp"

namespace mien::script {
namespace {

struct PhonemeState {
  UtteranceSpec utterance;
  std::optional<double> time;
  int sources = 0;  // text=, phones=, textgrid=, rhubarb= given
};

bool read_phoneme_time(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  s.time = r.number(a, "PHONEME attribute");
  if (!s.time) return false;
  if (*s.time < 0) {
    r.error(a, "time must not be negative");
    return false;
  }
  return true;
}

bool read_source(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s,
                 UtteranceSpec::Kind kind) {
  UtteranceSpec& u = s.utterance;
  ++s.sources;
  u.kind = kind;
  u.source = a.value();
  u.source_at = r.value_position(a);
  if (trim(u.source).empty()) {
    r.error(a, std::string(a.name()) + " is empty");
    return false;
  }
  return true;
}
bool read_text(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  return read_source(r, a, s, UtteranceSpec::Kind::text);
}
bool read_phones(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  return read_source(r, a, s, UtteranceSpec::Kind::phones);
}
bool read_textgrid(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  return read_source(r, a, s, UtteranceSpec::Kind::textgrid);
}
bool read_rhubarb(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  return read_source(r, a, s, UtteranceSpec::Kind::rhubarb);
}

bool read_tier(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  s.utterance.tier = a.value();
  s.utterance.tier_at = r.value_position(a);
  if (s.utterance.tier.empty()) {
    r.error(a, "tier is empty (the name of the TextGrid's phone tier)");
    return false;
  }
  return true;
}

bool read_voice(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  s.utterance.voice = trim(a.value());
  s.utterance.voice_at = r.value_position(a);
  return true;
}

bool read_rate(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  const auto v = r.number(a, "PHONEME attribute");
  if (!v) return false;
  if (*v < kMinSpeechRateWpm || *v > kMaxSpeechRateWpm || *v != std::floor(*v)) {
    r.error(a, "rate is in words per minute, a whole number in " + std::to_string(kMinSpeechRateWpm) + ".." +
                   std::to_string(kMaxSpeechRateWpm) + " (espeak-ng's range)");
    return false;
  }
  s.utterance.rate = static_cast<int>(*v);
  return true;
}

bool read_audio(const ElementReader& r, const pugi::xml_attribute& a, PhonemeState& s) {
  s.utterance.audio = a.value();
  s.utterance.audio_at = r.value_position(a);
  return true;
}

constexpr AttributeHandler<PhonemeState> kPhonemeAttributes[] = {
    {"time", read_phoneme_time}, {"text", read_text}, {"phones", read_phones}, {"textgrid", read_textgrid},
    {"rhubarb", read_rhubarb},   {"tier", read_tier}, {"voice", read_voice},   {"rate", read_rate},
    {"audio", read_audio},
};

// The combinations of attributes that make an utterance; one error at most.
bool check_combination(const ElementReader& r, const PhonemeState& s) {
  const UtteranceSpec& u = s.utterance;
  if (s.sources != 1) {
    r.error(s.sources == 0 ? "PHONEME needs one of text=\"...\", phones=\"...\", textgrid=\"FILE\" or rhubarb=\"FILE\""
                           : "PHONEME takes one of text, phones, textgrid and rhubarb, not several");
    return false;
  }
  if (!s.time) {
    r.error("PHONEME needs time=\"SECONDS\" (when the utterance starts)");
    return false;
  }
  if (u.kind != UtteranceSpec::Kind::text && (!u.voice.empty() || u.rate != 0)) {
    r.error("voice and rate apply to text=; phones, textgrid and rhubarb carry their own timing");
    return false;
  }
  if (u.kind == UtteranceSpec::Kind::text && !u.audio.empty()) {
    r.error("audio= goes with phones=, textgrid= or rhubarb=; text= is spoken by espeak-ng");
    return false;
  }
  if (!u.tier.empty() && u.kind != UtteranceSpec::Kind::textgrid) {
    r.error("tier= names a TextGrid's tier; it goes with textgrid=");
    return false;
  }
  return true;
}

}  // namespace

void read_phoneme(const ElementReader& r, MarkupContext& context) {
  PhonemeState s;
  UtteranceSpec& u = s.utterance;
  u.at = r.position();
  // Problems with a default voice (espeak-ng missing, say) point at the tag.
  u.voice_at = u.audio_at = u.source_at = u.tier_at = u.at;
  const bool ok = read_attributes(r, kPhonemeAttributes, s, nullptr,
                                  [](const std::string& name, const std::vector<std::string>& known) {
                                    return "unknown PHONEME attribute '" + name + "'" + suggest(name, known);
                                  });
  if (!ok || !check_combination(r, s)) return;
  if (u.voice.empty()) u.voice = "en-us";
  u.time = *s.time;
  context.script.utterances.push_back(std::move(u));
}

}  // namespace mien::script
