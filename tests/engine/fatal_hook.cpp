// The engine's fatal hook for test binaries: a broken invariant fails loudly.
#include <cstdio>
#include <cstdlib>

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "mien_fatal: %s\n", what);
  std::abort();
}
