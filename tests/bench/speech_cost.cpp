// The speech figure of docs/performance.md, both sides in one process:
// espeak-ng's synthesis of a paragraph alone, and the whole `mien frames`
// of a script speaking that paragraph (parse, synthesis, rehearsal, engine,
// CSV to /dev/null). espeak-ng is initialised before either is measured.
//   mien_speech_cost TEXT SCRIPT [ROUNDS]        wall time, medians and ratio
//   valgrind --tool=callgrind --toggle-collect=bench_synthesis_only ...   instructions of one side
//   valgrind --tool=callgrind --toggle-collect=bench_whole_frames ...      and of the other
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "commands/script.hpp"
#include "mien/speech/espeak.hpp"

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "fatal: %s\n", what);
  std::abort();
}

// Conservative: the samples are not kept, exactly as in the frames path, so
// the comparison is mien's work against espeak-ng's alone.
extern "C" __attribute__((noinline)) int bench_synthesis_only(const std::string* text) {
  mien::speech::SynthOptions options;
  options.keep_audio = false;
  auto r = mien::speech::synthesize(*text, "en-us", 0, options);
  return r ? static_cast<int>(r->segments.size()) : -1;
}

extern "C" __attribute__((noinline)) int bench_whole_frames(const std::string* script, std::FILE* sink) {
  std::ostringstream err;
  return mien::cli::command_frames(*script, "csv", sink, err);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: mien_speech_cost TEXT SCRIPT [ROUNDS]\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string script = argv[2];
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 1;
  std::FILE* sink = std::fopen("/dev/null", "w");
  if (sink == nullptr || !mien::speech::synthesize("warm up", "en-us")) return 1;
  std::vector<double> synth_ms, frames_ms;
  for (int i = 0; i < rounds; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    if (bench_synthesis_only(&text) <= 0) return 1;
    const auto t1 = std::chrono::steady_clock::now();
    if (bench_whole_frames(&script, sink) != 0) return 1;
    const auto t2 = std::chrono::steady_clock::now();
    synth_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    frames_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("rounds %d: synthesis alone %.2f ms, whole mien frames %.2f ms (medians), ratio %.3f\n", rounds,
              median(synth_ms), median(frames_ms), median(frames_ms) / median(synth_ms));
  return 0;
}
