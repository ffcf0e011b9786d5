// Internal (espeak.cpp, espeak_words.cpp): what one espeak-ng synthesis run
// collects, and the word alignment run on it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "mien/speech/espeak.hpp"
#include "mien/speech/espeak_events.hpp"

namespace mien::speech::detail {

// What one synthesis run collects; passed to espeak-ng as user_data.
struct Capture {
  std::vector<std::int16_t>* audio = nullptr;  // null: only count
  std::size_t sample_count = 0;
  std::vector<PhonemeEvent> phones;
  std::vector<Word> words;  // start_s holds the sample index until build_segments
  std::vector<std::size_t> first_phone;  // per word: index in `phones` of the first event after it
  int sample_rate = 22050;
};

// Every word of the text with its own start (a sample index here) and
// stress: the word events with their transcribed words, a joined pair
// split in two. Called with espeak-ng's engine lock held (it calls
// espeak_TextToPhonemes in the mode and voice of the run).
void mark_words(std::string_view text, Capture& cap);

}  // namespace mien::speech::detail
