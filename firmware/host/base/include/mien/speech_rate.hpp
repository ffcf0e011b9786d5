// The speech rates espeak-ng accepts, in words per minute (espeakRATE_MINIMUM
// and espeakRATE_MAXIMUM of speak_lib.h; firmware/host/speech/src/espeak.cpp
// asserts they agree). Here, not in mien/speech/, because the script reader
// checks rate= against it without linking espeak-ng.
#pragma once

namespace mien {

inline constexpr int kMinSpeechRateWpm = 80;
inline constexpr int kMaxSpeechRateWpm = 450;

}  // namespace mien
