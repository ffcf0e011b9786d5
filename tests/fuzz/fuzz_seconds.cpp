// libFuzzer target for time values (firmware/host/script/src/seconds.cpp: the
// markup's time=/duration= and the CLI's --from/--to), read exactly as
// nanoseconds. Findings beyond the sanitizers: a value beyond the documented
// bound, and tick conversion at every rate the markup allows.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mien/script/seconds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mien::script;
  const auto ns = parse_seconds(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!ns) return 0;
  if (*ns > kMaxNanoseconds || *ns < -kMaxNanoseconds) std::abort();
  for (const int hz : {1, 25, 100, 1000}) (void)ns_to_ticks(*ns, hz);
  (void)ns_to_seconds(*ns);
  return 0;
}
