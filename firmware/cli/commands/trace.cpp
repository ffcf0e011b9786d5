// `mien trace`: one parameter through the resolver, tick by tick. The run is
// the same as `mien frames` (session.hpp's play on the application's
// engine); an EngineObserver collects what the engine computed: the head's
// activations and block masks, each channel's own value and its value after
// the resolver, and the frame.
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "mien/engine/conflicts.hpp"
#include "mien/engine/observer.hpp"
#include "commands/script.hpp"
#include "commands/internal_error.hpp"
#include "mien/script/seconds.hpp"
#include "mien/compose/session.hpp"
#include "mien/script/names.hpp"

namespace mien::cli {

using compose::LoadedScript;
using compose::load_for_run;
using compose::play;
using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;
using script::Nanoseconds;
using script::kMaxNanoseconds;
using script::ns_to_ticks;
using script::parse_seconds;
using script::suggest;
namespace {

// v / 2^14 with 6 decimals, half away from zero: as the frames' CSV prints it.
std::string q14_text(std::int64_t v) {
  const bool negative = v < 0;
  const std::uint64_t micro = ((negative ? static_cast<std::uint64_t>(-v) : static_cast<std::uint64_t>(v)) * 1000000u +
                               (kOne / 2)) >> 14;
  char text[32];
  std::snprintf(text, sizeof text, "%s%llu.%06llu", negative && micro != 0 ? "-" : "",
                static_cast<unsigned long long>(micro / 1000000u), static_cast<unsigned long long>(micro % 1000000u));
  return text;
}

std::string seconds_text(Tick tick, int hz) {
  const std::int64_t micro = (static_cast<std::int64_t>(tick) * 1000000 + hz / 2) / hz;
  char text[32];
  std::snprintf(text, sizeof text, "%lld.%06lld", static_cast<long long>(micro / 1000000),
                static_cast<long long>(micro % 1000000));
  return text;
}

struct HeadInfo {
  std::array<std::uint64_t, kChannelCount> active{};
  std::array<std::uint64_t, kChannelCount> blocked{};
};

class TraceWriter final : public EngineObserver, public hal::FrameSink {
 public:
  TraceWriter(const EngineConfig& config, std::size_t param, Tick from, Tick to, std::FILE* out)
      : config_(config), param_(param), from_(from), to_(to), out_(out) {
    if (!expand_conflicts(config.conflicts, conflicts_)) failed_ = true;  // the engine accepted it: cannot happen
  }

  bool write_header() {
    std::string h = "tick\ttime";
    for (const char* name : kChannelNames) {
      const std::string c = name;
      h += "\t" + c + "\t" + c + "_resolved\t" + c + "_limit\t" + c + "_by";
    }
    h += "\tfinal\n";
    return put(h);
  }

  void on_head(Tick h, const std::array<std::uint64_t, kChannelCount>& active, const LookaheadEntry& entry) override {
    HeadInfo& info = heads_[h];
    info.active = active;
    for (std::size_t c = 0; c < kChannelCount; ++c) info.blocked[c] = entry.blocked[c].get();
  }

  void on_channel_values(Tick, const ChannelValues& own, std::uint32_t live) override {
    for (std::size_t c = 0; c < kChannelCount; ++c) own_[c] = ((live >> c) & 1u) != 0 ? own[c][param_] : 0;
  }

  void on_emit(Tick k, const ChannelValues& resolved, std::uint32_t live, const Frame& frame) override {
    if (k >= from_ && k <= to_) {
      std::string row = std::to_string(k) + "\t" + seconds_text(k, config_.tick_hz);
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        const bool is_live = ((live >> c) & 1u) != 0;
        const q14 after = is_live ? resolved[c][param_] : 0;
        row += "\t" + q14_text(own_[c]) + "\t" + q14_text(after) + "\t" + limit_of(k, c, is_live, after);
      }
      row += "\t" + q14_text(frame.value[param_]) + "\n";
      if (!put(row)) failed_ = true;
    }
    // Ψ← looks back at most Dmin+ ticks; older head ticks are done with.
    const Tick keep_from = k - config_.dmin_onset[param_] - 1;
    while (!heads_.empty() && heads_.begin()->first < keep_from) heads_.erase(heads_.begin());
  }

  bool write(const Frame&) override { return !failed_; }
  bool failed() const { return failed_; }

 private:
  bool blocked_at(Tick t, std::size_t c) const {
    const auto it = heads_.find(t);
    return it != heads_.end() && ((it->second.blocked[c] >> param_) & 1u) != 0;
  }

  // The higher channel and parameter whose activation at t blocks the
  // parameter in channel c: the first in priority order.
  std::string blocker_at(Tick t, std::size_t c) const {
    const auto it = heads_.find(t);
    if (it == heads_.end()) return "-";
    for (const Channel higher : config_.priority) {
      const std::size_t h = index(higher);
      if (h == c) break;
      const std::uint64_t culprits = it->second.active[h] & conflicts_[param_];
      if (culprits != 0)
        return std::string(kChannelNames[h]) + ":" + kParamInfo[static_cast<std::size_t>(__builtin_ctzll(culprits))].name;
    }
    return "-";
  }

  // "STATE\tBY": blocked outright at k (graded: "lowered" where the level
  // leaves it above 0), or limited by Ψ← (a block ended
  // less than Dmin+ ago) or Ψ→ (one starts within Dmin−), and by whom.
  std::string limit_of(Tick k, std::size_t c, bool is_live, q14 after) const {
    if (!is_live) return "-\t-";
    // The graded rule lowers a blocked parameter to a level rather than 0.
    if (blocked_at(k, c))
      return std::string(config_.resolution == Resolution::graded && after != 0 ? "lowered\t" : "blocked\t") +
             blocker_at(k, c);
    const q14 own = own_[c];
    if ((after < 0 ? -after : after) >= (own < 0 ? -own : own)) return "-\t-";
    std::optional<Tick> behind, ahead;  // the blocks Ψ← and Ψ→ come from
    for (Tick t = k - 1; t > k - config_.dmin_onset[param_] && t >= 0 && !behind; --t)
      if (blocked_at(t, c)) behind = t;
    for (Tick t = k + 1; t < k + config_.dmin_offset[param_] && !ahead; ++t)
      if (blocked_at(t, c)) ahead = t;
    if (behind && ahead)  // the engine takes the smaller Ψ; name the nearer block
      return std::string("\xCE\xA8\xE2\x86\x90\xCE\xA8\xE2\x86\x92\t") +
             blocker_at(k - *behind <= *ahead - k ? *behind : *ahead, c);
    if (behind) return "\xCE\xA8\xE2\x86\x90\t" + blocker_at(*behind, c);  // Ψ←
    if (ahead) return "\xCE\xA8\xE2\x86\x92\t" + blocker_at(*ahead, c);    // Ψ→
    return "limited\t-";
  }

  bool put(const std::string& s) { return std::fwrite(s.data(), 1, s.size(), out_) == s.size(); }

  const EngineConfig& config_;
  std::size_t param_;
  Tick from_, to_;
  std::FILE* out_;
  std::uint64_t conflicts_[kParamCount] = {};
  std::map<Tick, HeadInfo> heads_;
  std::array<q14, kChannelCount> own_{};
  bool failed_ = false;
};

std::optional<std::size_t> canonical_param(std::string_view name) {
  for (std::size_t p = 0; p < kParamCount; ++p)
    if (name == kParamInfo[p].name) return p;
  return std::nullopt;
}

// --from/--to: decimal seconds >= 0, read exactly.
std::optional<Nanoseconds> read_time_option(const std::string& option, const std::string& text, std::ostream& err) {
  const auto ns = parse_seconds(text);
  if (!ns || *ns < 0) {
    err << "mien: error: " << option << " must be a time in seconds >= 0, not '" << text << "'\n";
    return std::nullopt;
  }
  return ns;
}

}  // namespace

int command_trace(const std::string& path, const TraceOptions& options, std::FILE* out, std::ostream& err) {
  const auto param = canonical_param(options.param);
  if (!param) {
    std::vector<std::string> names;
    for (const auto& info : kParamInfo) names.emplace_back(info.name);
    err << "mien: error: --param: unknown parameter '" << options.param << "'" << suggest(options.param, names)
        << "; parameters are the columns of `mien frames`\n";
    return kExitBadInput;
  }
  std::optional<Nanoseconds> from = Nanoseconds{0};
  std::optional<Nanoseconds> to = kMaxNanoseconds;
  if (!options.from.empty()) from = read_time_option("--from", options.from, err);
  if (!options.to.empty()) to = read_time_option("--to", options.to, err);
  if (!from || !to) return kExitBadInput;
  if (*from > *to) {
    err << "mien: error: --from (" << options.from << " s) is after --to (" << options.to << " s)\n";
    return kExitBadInput;
  }
  LoadedScript loaded;
  if (const int code = load_for_run(path, {}, loaded, err); code != kExitOk) return code;
  const int hz = loaded.script.config.tick_hz;
  TraceWriter writer(loaded.script.config, *param, static_cast<Tick>(ns_to_ticks(*from, hz)),
                     static_cast<Tick>(std::min<std::int64_t>(ns_to_ticks(*to, hz), 0x7FFFFFFF)), out);
  if (!writer.write_header()) {
    err << "mien: cannot write the trace to stdout\n";
    return kExitFailure;
  }
  const firmware::RunResult r = play(loaded.script, writer, &writer);
  if (r.sink_failed || writer.failed() || std::fflush(out) != 0) {
    err << "mien: cannot write the trace to stdout\n";
    return kExitFailure;
  }
  if (!mien::ok(r.status)) {
    return report_internal_error(r.status, err);
  }
  return kExitOk;
}

}  // namespace mien::cli
