// libFuzzer target for the IPA route to visemes (firmware/host/speech/src/ipa.cpp):
// TextGrid labels that are not ARPAbet and espeak-ng's IPA phonemes, any
// bytes (invalid UTF-8 included), never a crash or an out-of-range viseme;
// and the English mnemonic table's lookup.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mien/speech/viseme.hpp"

namespace {

void check(const mien::speech::PhoneVisemes& v) {
  if (static_cast<std::size_t>(v.first) >= mien::kVisemeCount) std::abort();
  if (v.second && static_cast<std::size_t>(*v.second) >= mien::kVisemeCount) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check(mien::speech::visemes_for_ipa(text));
  check(mien::speech::visemes_for_mnemonic(text));  // phones= items and TextGrid mnemonics
  return 0;
}
