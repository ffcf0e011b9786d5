// Errors are values: every fallible engine call returns a Status, or a
// Result<T> (result.hpp: a value or a Status, with MIEN_TRY) when it also
// produces a value. docs/errors.md has the idiom.
#pragma once
#include <cstdint>

namespace mien {

enum class [[nodiscard]] Status : std::uint8_t {
  ok = 0,
  invalid_config,      // a configuration value is out of its documented range
  invalid_movement,    // bad times, durations or targets
  out_of_order,        // a channel's movements must be added by increasing start
  nested_movement,     // Ts2 > Ts1 and Te2 > Te1 violated (paper §5.2)
  late_movement,       // starts before the engine's lookahead head: too late to plan
  capacity_exceeded,   // a fixed capacity (movements, segments) is full
  ring_full,           // frame ring has no room: the consumer must drain first
  not_configured,
};

constexpr bool ok(Status s) { return s == Status::ok; }

const char* status_name(Status s);

// The one fatal hook for broken invariants (never for bad input). The
// application defines it; it must not return.
extern "C" [[noreturn]] void mien_fatal(const char* what);

}  // namespace mien
