#include "commands/compile.hpp"
#include "commands/internal_error.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "mien/cue/encoder.hpp"
#include "mien/compose/cue_script.hpp"
#include "mien/hal/whole_file.hpp"
#include "mien/compose/session.hpp"

namespace mien::cli {
namespace {

bool write_whole(const std::string& output, const std::vector<std::uint8_t>& bytes, std::ostream& err) {
  std::string why;
  if (hal::write_file_whole(output, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), why))
    return true;
  err << "mien: " << why << '\n';
  return false;
}

// The host plays scripts on firmware::AppEngine, which holds more than the
// default Engine<> a cue is measured on (a board's): a script that plays on
// the host may not fit a board. Bad input for `mien compile`, not an
// internal error (found by fuzz_markup: dmin_offset="5.4" at 50 Hz).
std::string exceeds_board_message(Status s, const cue::CuePlan& plan) {
  if (s == Status::capacity_exceeded)
    return "the script holds more movements in one channel (a board holds " + std::to_string(kDefaultSlotsPerChannel) +
           ") or phoneme segments (" + std::to_string(kDefaultSegmentCapacity) +
           ") at once than a board's engine; spread the movements or the speech out";
  Tick lookahead = 0;
  for (const Tick t : plan.config.dmin_offset) lookahead = std::max(lookahead, t);
  return "Dmin- of " + std::to_string(lookahead) + " ticks (dmin_offset) is more than a board's engine looks ahead (" +
         std::to_string(kDefaultLookaheadCapacity - 1) + " ticks at " + std::to_string(plan.config.tick_hz) +
         " Hz); lower dmin_offset in the CONFIG";
}

}  // namespace

int command_compile(const std::string& path, const std::string& output, std::ostream& err) {
  compose::LoadedScript loaded;
  if (const int code = compose::load_for_run(path, {}, loaded, err); code != firmware::kExitOk) return code;
  const cue::CuePlan plan = compose::cue_plan_of(loaded.script);
  const Result<cue::Needs> needs = cue::measure_needs(plan);
  if (!needs) {
    const Status s = needs.error();
    if (s == Status::invalid_config || s == Status::capacity_exceeded) {
      err << format_diagnostic(path, {{1, 1}, "cue: " + exceeds_board_message(s, plan)}) << '\n';
      return firmware::kExitBadInput;
    }
    return report_internal_error(s, err);
  }
  const Expected<std::vector<std::uint8_t>> bytes = cue::encode_cue(plan, *needs);
  if (!bytes) {
    err << format_diagnostic(path, bytes.error()) << '\n';
    return firmware::kExitBadInput;
  }
  return write_whole(output, *bytes, err) ? firmware::kExitOk : firmware::kExitFailure;
}

}  // namespace mien::cli
