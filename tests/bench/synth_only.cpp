// The baseline of docs/performance.md's speech figure: espeak-ng's synthesis
// of a text alone (phoneme events and audio, through the same wrapper the
// front-end uses), with nothing of mien's engine.
// Usage: mien_synth_only TEXTFILE [VOICE]
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "mien/speech/espeak.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: mien_synth_only TEXTFILE [VOICE]\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto r = mien::speech::synthesize(text, argc > 2 ? argv[2] : "en-us");
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().message.c_str());
    return 1;
  }
  std::printf("%zu segments, %.2f s of audio\n", r->segments.size(), r->duration_s());
  return 0;
}
