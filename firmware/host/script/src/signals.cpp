// The shapes of conversational signals and head lexemes, as one table.
// Levels are fractions of a parameter's range at intensity 1; angles signed,
// mien's convention: head_pitch > 0 raises the chin, head_yaw > 0 turns to
// the face's left, head_roll > 0 tilts towards its left shoulder.
#include "mien/script/signals.hpp"

#include <array>
#include <cmath>

namespace mien::script {
namespace {

// One movement of a shape, times in per-mille: start and end of one cycle
// (one repeat), onset and offset of the movement's own duration.
struct SignalPart {
  int start_permille, end_permille;
  int onset_permille, offset_permille;
  double level;  // × the shape's amplitude × intensity; the sign is the direction
};

struct SignalShape {
  SignalType type;
  const char* name;
  SignalUse use;
  std::array<Param, 4> params;  // moved together, each to level × amplitude
  std::size_t param_count;
  double amplitude;  // at intensity 1
  std::array<SignalPart, 3> parts;
  std::size_t part_count;
};

// Blinks (reference-data.md "Blinks"): closing ≈ 100 ms, reopening slower
// (150–250 ms): a third of the duration to close, two thirds to open (0.1 +
// 0.2 s at the default 0.3 s). Nod: down, then back up past rest a little
// while the first movement releases, then rest: two movements one after
// the other, each with its own onset and offset. (Overlapping, the second
// would concatenate (paper §5.2) and rise over Do·log2(1 + step): a snap of
// 0.07 in one tick at 100 Hz; this way no tick moves the head by more than
// 0.02 up to intensity 0.8 in a 0.5 s nod.)
// Shake: left, right, left, each overlapping the one before. Amplitudes at
// intensity 1 are a clear conversational gesture, not the joint's range
// (head_pitch 0.25 of its range, ~10 degrees on a ±40 degree head).
constexpr SignalShape kShapes[] = {
    {SignalType::blink, "blink", SignalUse::blink_tag,
     {Param::orbicularis_oculi_palpebralis_l, Param::orbicularis_oculi_palpebralis_r}, 2, 1.0,
     {{{0, 1000, 333, 667, 1.0}}}, 1},
    {SignalType::brow_raise, "brow_raise", SignalUse::convsignal,
     {Param::frontalis_medialis_l, Param::frontalis_medialis_r, Param::frontalis_lateralis_l,
      Param::frontalis_lateralis_r}, 4, 1.0,
     {{{0, 1000, 250, 350, 1.0}}}, 1},
    {SignalType::brow_frown, "brow_frown", SignalUse::convsignal,
     {Param::corrugator_supercilii_l, Param::corrugator_supercilii_r, Param::depressor_supercilii_l,
      Param::depressor_supercilii_r}, 4, 1.0,
     {{{0, 1000, 250, 350, 1.0}}}, 1},
    {SignalType::wink_l, "wink_l", SignalUse::convsignal, {Param::orbicularis_oculi_palpebralis_l}, 1, 1.0,
     {{{0, 1000, 250, 450, 1.0}}}, 1},
    {SignalType::wink_r, "wink_r", SignalUse::convsignal, {Param::orbicularis_oculi_palpebralis_r}, 1, 1.0,
     {{{0, 1000, 250, 450, 1.0}}}, 1},
    {SignalType::nod, "nod", SignalUse::convsignal_and_head, {Param::head_pitch}, 1, 0.25,
     {{{0, 650, 500, 500, -1.0}, {650, 1000, 500, 500, 0.3}}}, 2},
    {SignalType::shake, "shake", SignalUse::convsignal_and_head, {Param::head_yaw}, 1, 0.3,
     {{{0, 450, 450, 450, 1.0}, {300, 750, 450, 450, -1.0}, {600, 1000, 450, 500, 0.6}}}, 3},
    {SignalType::tilt, "tilt", SignalUse::head, {Param::head_roll}, 1, 0.3, {{{0, 1000, 300, 300, 1.0}}}, 1},
};

const SignalShape& shape_of(SignalType type) {
  for (const SignalShape& s : kShapes)
    if (s.type == type) return s;
  return kShapes[0];  // every SignalType has a row
}

Nanoseconds permille_of(Nanoseconds ns, int permille) { return ns * permille / 1000; }

}  // namespace

std::string_view signal_name(SignalType type) { return shape_of(type).name; }

std::optional<SignalType> signal_by_name(std::string_view name) {
  for (const SignalShape& s : kShapes)
    if (name == s.name) return s.type;
  return std::nullopt;
}

bool signal_allowed(SignalType type, bool head_lexemes) {
  const SignalUse use = shape_of(type).use;
  if (head_lexemes) return use == SignalUse::head || use == SignalUse::convsignal_and_head;
  return use == SignalUse::convsignal || use == SignalUse::convsignal_and_head;
}

std::vector<std::string> signal_names(bool head_lexemes) {
  std::vector<std::string> names;
  for (const SignalShape& s : kShapes)
    if (signal_allowed(s.type, head_lexemes)) names.emplace_back(s.name);
  return names;
}

std::size_t signal_movement_count(const Signal& signal) {
  return shape_of(signal.type).part_count * static_cast<std::size_t>(signal.repeat < 1 ? 1 : signal.repeat);
}

void append_signal(const Signal& signal, Channel channel, Position at, std::vector<PlannedMovement>& plan) {
  const SignalShape& shape = shape_of(signal.type);
  const int repeats = signal.repeat < 1 ? 1 : signal.repeat;
  const Nanoseconds cycle = signal.duration / repeats;
  for (int r = 0; r < repeats; ++r) {
    const Nanoseconds cycle_start = signal.start + cycle * r;
    for (std::size_t i = 0; i < shape.part_count; ++i) {
      const SignalPart& part = shape.parts[i];
      PlannedMovement m;
      m.channel = channel;
      m.at = at;
      m.time = cycle_start + permille_of(cycle, part.start_permille);
      m.duration = permille_of(cycle, part.end_permille) - permille_of(cycle, part.start_permille);
      m.onset = permille_of(m.duration, part.onset_permille);
      m.offset = permille_of(m.duration, part.offset_permille);
      if (m.onset + m.offset > m.duration) m.offset = m.duration - m.onset;
      for (std::size_t p = 0; p < shape.param_count; ++p)
        m.target[index(shape.params[p])] = part.level * shape.amplitude * signal.intensity;
      plan.push_back(m);
    }
  }
}

}  // namespace mien::script
