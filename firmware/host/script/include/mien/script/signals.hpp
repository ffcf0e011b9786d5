// Conversational signals and head lexemes as data: which movements a blink,
// brow raise, brow frown, wink, nod, shake or tilt is made of. The markup
// (BLINK, CONVSIGNAL, HEAD type=) and the generators of conversational
// signals from the spoken words both build them here, so a nod looks the
// same whoever asks for it. The shapes: docs/markup.md, "Signal shapes".
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mien/engine/channel.hpp"
#include "mien/script/plan.hpp"
#include "mien/script/seconds.hpp"

namespace mien::script {

enum class SignalType : std::uint8_t { blink, brow_raise, brow_frown, wink_l, wink_r, nod, shake, tilt };

// Which tag may name a signal (by type=).
enum class SignalUse : std::uint8_t { blink_tag, convsignal, convsignal_and_head, head };

struct Signal {
  SignalType type = SignalType::blink;
  Nanoseconds start = 0;
  Nanoseconds duration = 0;  // > 0: the whole signal, all repeats
  double intensity = 1;      // [0, 1]: scales the shape's levels
  int repeat = 1;            // >= 1: the shape played this many times within duration
};

// The name as the markup writes it ("brow_raise").
std::string_view signal_name(SignalType type);
std::optional<SignalType> signal_by_name(std::string_view name);
// The names CONVSIGNAL type= (conversational) or HEAD type= (head lexemes)
// accepts, in table order: for messages and suggestions.
std::vector<std::string> signal_names(bool head_lexemes);
bool signal_allowed(SignalType type, bool head_lexemes);

// How many movements the signal is made of (per repeat times repeat):
// a chain of overlapping movements on one channel, each starting and
// ending after the one before (paper §5.2).
std::size_t signal_movement_count(const Signal& signal);

// Appends the signal's movements on channel to plan, each marked with at.
void append_signal(const Signal& signal, Channel channel, Position at, std::vector<PlannedMovement>& plan);

}  // namespace mien::script
