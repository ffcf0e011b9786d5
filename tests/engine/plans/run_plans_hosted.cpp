// Hosted runner of the cross-architecture plans (x86-64, arm64 under qemu).
#include <cstdio>
#include <cstdlib>

#include "plans.hpp"

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "fatal: %s\n", what);
  std::abort();
}

int main() {
  const int failures = mien::plans::run_all([](const char* s) { std::fputs(s, stdout); });
  return failures == 0 ? 0 : 1;
}
