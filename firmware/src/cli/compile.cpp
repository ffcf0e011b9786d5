#include "compile.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "mien/firmware/cue/encoder.hpp"
#include "mien/frontend/cue_script.hpp"
#include "mien/hal/whole_file.hpp"
#include "mien/frontend/session.hpp"

namespace mien::cli {
namespace {

bool write_whole(const std::string& output, const std::vector<std::uint8_t>& bytes, std::ostream& err) {
  std::string why;
  if (hal::write_file_whole(output, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), why))
    return true;
  err << "mien: " << why << '\n';
  return false;
}

}  // namespace

int command_compile(const std::string& path, const std::string& output, std::ostream& err) {
  frontend::LoadedScript loaded;
  if (const int code = frontend::load_for_run(path, {}, loaded, err); code != frontend::kExitOk) return code;
  const cue::CuePlan plan = frontend::cue_plan_of(loaded.script);
  const Result<cue::Needs> needs = cue::measure_needs(plan);
  if (!needs) {
    err << "mien: internal error: " << status_name(needs.error()) << " after validation\n";
    return frontend::kExitFailure;
  }
  const Expected<std::vector<std::uint8_t>> bytes = cue::encode_cue(plan, *needs);
  if (!bytes) {
    err << format_diagnostic(path, bytes.error()) << '\n';
    return frontend::kExitBadInput;
  }
  return write_whole(output, *bytes, err) ? frontend::kExitOk : frontend::kExitFailure;
}

}  // namespace mien::cli
