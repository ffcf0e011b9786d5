// espeak-ng's phoneme events -> segments: classify each event, absorb the
// language-switch markers, merge pauses, then add the lead-in and the tail.
#include "mien/speech/espeak_events.hpp"

#include <algorithm>
#include <cmath>

#include "mien/speech/viseme.hpp"

namespace mien::speech {

namespace {

// An espeak-ng phoneme with no IPA name lasting at least this long is taken
// as a pause; shorter ones (";" palatal off-glides, "@-" epenthetic schwas,
// very short word-boundary pauses) take a neighbour's shape. Measured over
// all 131 voices: 94 % of such non-pauses are shorter, true pauses that are
// shorter are mostly zero-length.
constexpr double kEmptyIpaPauseS = 0.060;

struct Item {
  std::size_t a = 0, b = 0;  // samples [a, b)
  std::string ipa, mnemonic;
  PhoneVisemes v;
  bool marker = false;
};

Item pause_item(std::size_t a, std::size_t b) {
  Item p;
  p.v.kind = PhoneKind::pause;
  p.a = a;
  p.b = b;
  return p;
}

// Each event with its sample extent (to the next event, the last to `total`)
// and its kind: a marker, a pause, a sound, or a sound shaped by its neighbours.
std::vector<Item> classify(const std::vector<PhonemeEvent>& events, const std::vector<std::string>& mnemonics,
                           std::size_t total, double sample_rate) {
  const auto empty_pause_samples = static_cast<std::size_t>(kEmptyIpaPauseS * sample_rate);
  std::vector<Item> items;
  items.reserve(events.size() + 2);
  std::size_t prev = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    Item it;
    it.a = std::clamp(events[i].sample, prev, total);
    prev = it.a;
    it.ipa = events[i].name;
    if (!mnemonics.empty()) it.mnemonic = mnemonics[i];
    items.push_back(std::move(it));
  }
  for (std::size_t i = 0; i < items.size(); ++i) items[i].b = i + 1 < items.size() ? items[i + 1].a : total;
  for (std::size_t i = 0; i < items.size(); ++i) {
    Item& it = items[i];
    if (!it.ipa.empty() && it.ipa.front() == '(') {
      it.marker = true;  // language switch "(en)": its time goes to the next phoneme
    } else if (it.ipa.empty()) {
      const bool edge = i == 0 || i + 1 == items.size();
      it.v.kind = (edge || it.b - it.a >= empty_pause_samples) ? PhoneKind::pause : PhoneKind::neighbour;
    } else {
      it.v = visemes_for_ipa(it.ipa);
      if (it.v.kind == PhoneKind::unknown) it.v = PhoneVisemes{PhoneKind::neighbour, Viseme::sil, {}, false};
    }
  }
  return items;
}

// The leading silence before the first event, markers absorbed (their time
// goes to the next phoneme, or to the last item at the end), zero-length
// phonemes dropped, consecutive pauses merged.
std::vector<Item> sequence(std::vector<Item>& items, std::size_t total) {
  std::vector<Item> seq;
  seq.reserve(items.size() + 2);
  auto push = [&](Item it) {
    if (it.b <= it.a) return;
    if (it.v.kind == PhoneKind::pause && !seq.empty() && seq.back().v.kind == PhoneKind::pause) {
      seq.back().b = it.b;
      return;
    }
    seq.push_back(std::move(it));
  };
  push(pause_item(0, items.empty() ? total : items.front().a));
  constexpr std::size_t kNoMarker = static_cast<std::size_t>(-1);
  std::size_t carry = kNoMarker;  // start of a marker waiting for the next phoneme
  for (Item& it : items) {
    if (it.marker) {
      if (carry == kNoMarker) carry = it.a;
      continue;
    }
    if (carry != kNoMarker) {
      it.a = carry;
      carry = kNoMarker;
    }
    push(std::move(it));
  }
  if (carry != kNoMarker) {
    if (!seq.empty()) seq.back().b = total;
    else push(pause_item(carry, total));
  }
  return seq;
}

// The first sound starts at >= lead_samples: everything shifts by the
// padding returned, the opening pause grows to cover it. Every utterance
// opens with silence, so the padding is at least 1 without one.
std::size_t add_lead_in(std::vector<Item>& seq, std::size_t lead_samples) {
  const std::size_t existing_lead = (!seq.empty() && seq.front().v.kind == PhoneKind::pause) ? seq.front().b : 0;
  std::size_t pad = lead_samples > existing_lead ? lead_samples - existing_lead : 0;
  if (existing_lead == 0 && pad == 0) pad = 1;
  if (pad == 0) return 0;
  for (Item& it : seq) {
    it.a += pad;
    it.b += pad;
  }
  if (!seq.empty() && seq.front().v.kind == PhoneKind::pause) seq.front().a = 0;
  else seq.insert(seq.begin(), pause_item(0, pad));
  return pad;
}

// A closing silence of at least min_tail samples after `end`: the extra
// samples returned.
std::size_t add_tail(std::vector<Item>& seq, std::size_t min_tail, std::size_t end) {
  const std::size_t existing_tail =
      (!seq.empty() && seq.back().v.kind == PhoneKind::pause) ? seq.back().b - seq.back().a : 0;
  if (existing_tail >= min_tail) return 0;
  const std::size_t extra = min_tail - existing_tail;
  if (existing_tail > 0) seq.back().b += extra;
  else seq.push_back(pause_item(end, end + extra));
  return extra;
}

std::vector<Segment> to_segments(const std::vector<Item>& seq, double sample_rate) {
  std::vector<Segment> segments;
  segments.reserve(seq.size());
  std::vector<PhoneKind> kinds;
  kinds.reserve(seq.size());
  for (const Item& it : seq) {
    Segment s;
    s.start_s = static_cast<double>(it.a) / sample_rate;
    s.end_s = static_cast<double>(it.b) / sample_rate;
    if (it.v.kind == PhoneKind::pause) {
      s.phoneme = "_";
      s.ipa = "_";
      s.viseme = Viseme::sil;
    } else {
      s.phoneme = it.mnemonic;
      s.ipa = it.ipa;
      s.viseme = it.v.first;
      s.second_half = it.v.second;
      s.reduced = it.v.reduced;
    }
    segments.push_back(std::move(s));
    kinds.push_back(it.v.kind);
  }
  resolve_neighbours(segments, kinds);
  return segments;
}

}  // namespace

SilencePadding build_segments(const std::vector<PhonemeEvent>& events, const std::vector<std::string>& mnemonics,
                              const SynthOptions& options, Synthesis& out) {
  std::vector<Item> items = classify(events, mnemonics, out.sample_count, out.sample_rate);
  std::vector<Item> seq = sequence(items, out.sample_count);
  SilencePadding pad;
  pad.lead = add_lead_in(seq, static_cast<std::size_t>(std::llround(options.lead_in_s * out.sample_rate)));
  out.sample_count += pad.lead;
  for (Word& w : out.words) w.start_s = (w.start_s + static_cast<double>(pad.lead)) / out.sample_rate;
  const auto min_tail = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(options.min_tail_s * out.sample_rate)));
  pad.tail = add_tail(seq, min_tail, out.sample_count);
  out.sample_count += pad.tail;
  out.segments = to_segments(seq, out.sample_rate);
  return pad;
}

}  // namespace mien::speech
