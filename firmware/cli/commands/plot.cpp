// `mien plot FILE --params a,b,c -o fig.svg|fig.png`: parameter curves over
// time (seconds, contraction level), one colour per parameter, a legend.
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "mien/engine/engine.hpp"
#include "mien/engine/observer.hpp"
#include "mien/engine/params.hpp"
#include "mien/hal/whole_file.hpp"
#include "mien/sim/plot.hpp"
#include "mien/sim/png.hpp"
#include "commands/sim.hpp"

namespace mien::cli {

using compose::play;
namespace {

bool find_param(const std::string& name, std::size_t& out) {
  for (std::size_t p = 0; p < kParamCount; ++p)
    if (name == kParamInfo[p].name) {
      out = p;
      return true;
    }
  return false;
}

// A close parameter name for a typo: the one sharing the longest prefix.
std::string closest_param(const std::string& name) {
  std::size_t best = 0, best_len = 0;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const std::string candidate = kParamInfo[p].name;
    std::size_t n = 0;
    while (n < name.size() && n < candidate.size() && name[n] == candidate[n]) ++n;
    if (n > best_len) {
      best_len = n;
      best = p;
    }
  }
  return best_len >= 3 ? kParamInfo[best].name : "";
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool write_text(const std::string& path, const std::string& text, std::ostream& err) {
  std::string why;
  if (hal::write_file_whole(path, text, why)) return true;
  err << "mien: " << why << '\n';
  return false;
}

// Where the resolver held a parameter back (--trace): ticks at which some
// channel wants it (its own value above ε) and the blocks or Ψ± of paper §6
// leave that channel less. The same run as the frames (an observer on play()).
class HeldBack final : public EngineObserver, public hal::FrameSink {
 public:
  HeldBack(std::size_t param, q14 threshold) : param_(param), threshold_(threshold) {}
  void on_head(Tick, const std::array<std::uint64_t, kChannelCount>&, const LookaheadEntry&) override {}
  void on_channel_values(Tick, const ChannelValues& own, std::uint32_t live) override {
    own_ = own;
    live_ = live;
  }
  void on_emit(Tick k, const ChannelValues& resolved, std::uint32_t live, const Frame&) override {
    bool held = false;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      if ((((live & live_) >> c) & 1u) == 0) continue;
      const q14 want = own_[c][param_] < 0 ? -own_[c][param_] : own_[c][param_];
      const q14 got = resolved[c][param_] < 0 ? -resolved[c][param_] : resolved[c][param_];
      held |= want > threshold_ && got < want;
    }
    if (held) ticks.push_back(k);
  }
  bool write(const Frame&) override { return true; }
  std::vector<Tick> ticks;  // in order

 private:
  std::size_t param_;
  q14 threshold_;
  ChannelValues own_{};
  std::uint32_t live_ = 0;
};

}  // namespace

int run_plot(const PlotOptions& o, std::ostream& err) {
  int width = 0, height = 0;
  if (!parse_size(o.size, width, height, err)) return firmware::kExitBadInput;
  const bool svg = ends_with(o.output, ".svg");
  if (!svg && !ends_with(o.output, ".png")) {
    err << "mien: error: -o must name a .svg or .png file, not '" << o.output << "'\n";
    return firmware::kExitBadInput;
  }
  std::vector<std::size_t> chosen;
  std::istringstream names(o.params);
  std::string name;
  bool bad = false;
  while (std::getline(names, name, ',')) {
    std::size_t p = 0;
    if (!find_param(name, p)) {
      const std::string near = closest_param(name);
      err << "mien: error: --params: unknown parameter '" << name << "'"
          << (near.empty() ? std::string() : " (did you mean '" + near + "'?)") << '\n';
      bad = true;
      continue;
    }
    chosen.push_back(p);
  }
  if (chosen.empty() && !bad) {
    err << "mien: error: --params names no parameter\n";
    return firmware::kExitBadInput;
  }
  std::size_t traced = 0;
  if (!o.trace.empty() && !find_param(o.trace, traced)) {
    const std::string near = closest_param(o.trace);
    err << "mien: error: --trace: unknown parameter '" << o.trace << "'"
        << (near.empty() ? std::string() : " (did you mean '" + near + "'?)") << '\n';
    bad = true;
  }
  if (bad) return firmware::kExitBadInput;

  compose::LoadedScript loaded;
  if (const int code = compose::load_for_run(o.file, compose::SpeechOptions{}, loaded, err); code != firmware::kExitOk)
    return code;
  std::vector<hal::SimFrame> frames;
  if (!collect_frames(loaded.script, loaded.script.config.tick_hz, frames, err)) return firmware::kExitFailure;

  sim::PlotData data;
  data.sample_rate_hz = loaded.script.config.tick_hz;
  for (const std::size_t p : chosen) {
    sim::PlotSeries s;
    s.name = kParamInfo[p].name;
    for (const auto& f : frames) s.values.push_back(f.value[p]);
    data.series.push_back(std::move(s));
    if (is_signed(p)) data.signed_range = true;
  }
  if (!o.trace.empty()) {
    HeldBack held(traced, loaded.script.config.threshold);
    if (!ok(compose::play(loaded.script, held, &held).status)) return firmware::kExitFailure;
    std::size_t series = 0;
    for (std::size_t i = 0; i < chosen.size(); ++i)
      if (chosen[i] == traced) series = i;
    const double hz = loaded.script.config.tick_hz;
    for (std::size_t i = 0; i < held.ticks.size();) {  // runs of consecutive ticks
      std::size_t j = i;
      while (j + 1 < held.ticks.size() && held.ticks[j + 1] == held.ticks[j] + 1) ++j;
      data.shaded.push_back({series, held.ticks[i] / hz, (held.ticks[j] + 1) / hz});
      i = j + 1;
    }
  }
  const sim::PlotSize size{width, height};
  if (svg) return write_text(o.output, sim::plot_svg(data, size), err) ? firmware::kExitOk : firmware::kExitFailure;
  std::string error;
  if (!sim::write_png(o.output, sim::plot_image(data, size), error)) {
    err << "mien: " << error << '\n';
    return firmware::kExitFailure;
  }
  return firmware::kExitOk;
}

}  // namespace mien::cli
