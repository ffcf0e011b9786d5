// Cortex-M4 runner of the cross-architecture plans: the same lines the host
// prints, over semihosting. Linked with the heap/exception ban.
#include "mien/hal/semihosting.hpp"
#include "plans.hpp"

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  namespace sh = mien::hal::semihosting;
  sh::write("mien_fatal: ", sh::Stream::err);
  sh::write(what, sh::Stream::err);
  sh::write("\n", sh::Stream::err);
  sh::exit(70);
}

int main() {
  const int failures = mien::plans::run_all([](const char* s) { mien::hal::semihosting::write(s); });
  return failures == 0 ? 0 : 1;
}
