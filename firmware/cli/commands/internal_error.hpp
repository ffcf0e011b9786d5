// The one report of an engine status on a plan that validation admitted: a
// bug in mien, not a problem of the input, so exit 1 (not 2, bad input).
#pragma once
#include <ostream>

#include "mien/engine/status.hpp"
#include "mien/firmware/exit_codes.hpp"

namespace mien::cli {

// Writes "mien: internal error: STATUS after validation" and returns the exit status.
inline int report_internal_error(Status s, std::ostream& err) {
  err << "mien: internal error: " << status_name(s) << " after validation\n";
  return firmware::kExitFailure;
}

}  // namespace mien::cli
