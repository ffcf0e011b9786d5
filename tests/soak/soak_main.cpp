// mien_soak: the soak test's command line (scripts/soak runs it).
//   mien_soak [MINUTES] [--seed N] [--out DIR] [--espeak] [--progress]
//             [--chunk-seconds S] [--time-ratio R|off] [--heap-growth BYTES]
//   mien_soak --replay CHUNK.xml     one saved chunk through the same checks
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <unistd.h>

#include "soak_runner.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "mien_soak: " << why << "\n"
            << "usage: mien_soak [MINUTES] [--seed N] [--out DIR] [--espeak] [--progress] [--chunk-seconds S]\n"
            << "                 [--time-ratio R|off] [--heap-growth BYTES] | --replay CHUNK.xml\n";
  return 2;
}

bool number(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end != nullptr && *end == '\0' && out >= 0;
}

}  // namespace

// glibc's per-thread caches keep up to 7 freed blocks of each small size
// and count them as in use, so the heap figure crept up by ~16 KiB over an
// hour without any leak as the caches filled. The soak runs itself again
// with them off (ASan has its own allocator and statistics).
void without_malloc_caches(char** argv) {
#if !defined(__SANITIZE_ADDRESS__)
  if (std::getenv("MIEN_SOAK_NO_TCACHE") != nullptr) return;
  const char* old = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = std::string(old != nullptr && *old != '\0' ? std::string(old) + ":" : "") +
                               "glibc.malloc.tcache_count=0";
  setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  setenv("MIEN_SOAK_NO_TCACHE", "1", 1);
  execv("/proc/self/exe", argv);  // returns only on failure: run as we are
#else
  (void)argv;
#endif
}

int main(int argc, char** argv) {
  without_malloc_caches(argv);
  mien::soak::SoakOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](double& out) {
      if (i + 1 >= argc || !number(argv[i + 1], out)) return false;
      ++i;
      return true;
    };
    double v = 0;
    if (a == "--seed") {
      if (i + 1 >= argc) return usage("--seed needs a whole number");
      char* end = nullptr;
      o.seed = std::strtoull(argv[++i], &end, 10);
      if (end == nullptr || *end != '\0') return usage("--seed needs a whole number");
    } else if (a == "--minutes" || (a[0] != '-' && number(a, v))) {
      if (a == "--minutes" && !value(v)) return usage("--minutes needs a number");
      if (v <= 0 || v > 24 * 60) return usage("minutes: more than 0, at most a day");
      o.minutes = v;
    } else if (a == "--out" && i + 1 < argc) {
      o.out_dir = argv[++i];
    } else if (a == "--replay" && i + 1 < argc) {
      o.replay = argv[++i];
    } else if (a == "--espeak") {
      o.espeak = true;
    } else if (a == "--progress") {
      o.progress = true;
    } else if (a == "--chunk-seconds") {
      if (!value(v) || v < 5 || v > 600) return usage("--chunk-seconds: 5..600");
      o.chunk_seconds = static_cast<int>(v);
    } else if (a == "--time-ratio" && i + 1 < argc && std::string(argv[i + 1]) == "off") {
      ++i;  // no wall-clock check (ctest's short runs: their tick times depend on the machine's load)
      o.time_ratio_limit = 0;
    } else if (a == "--time-ratio") {
      if (!value(v) || v < 1) return usage("--time-ratio: at least 1, or off");
      o.time_ratio_limit = v;
    } else if (a == "--inject-leak") {  // checks the heap check: leaks this many bytes a chunk
      if (!value(v)) return usage("--inject-leak: bytes");
      o.inject_leak_bytes = static_cast<std::size_t>(v);
    } else if (a == "--inject-slowdown") {  // checks the time check: ticks get slower over the run
      o.inject_slowdown = true;
    } else if (a == "--heap-growth") {
      if (!value(v)) return usage("--heap-growth: bytes");
      o.heap_growth_limit = static_cast<std::size_t>(v);
    } else {
      return usage("unknown argument " + a);
    }
  }
  return mien::soak::run_soak(o, std::cout, std::cerr);
}
