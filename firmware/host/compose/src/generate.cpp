#include "mien/compose/generate.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "mien/engine/generators.hpp"
#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/frame_sink.hpp"
#include "mien/script/plan.hpp"

namespace mien::compose {

using script::merge_movements;

using script::SourcedMovement;

using script::Script;
namespace {

// The script as the generators see it: when it speaks, and where its
// scripted movements are on each channel.
class ScriptContext final : public PlanContext {
 public:
  explicit ScriptContext(const Script& script) {
    for (const SourcedMovement& m : script.movements) spans_[index(m.spec.channel)].push_back({m.spec.start, m.spec.end});
    // Speaking: the utterances' sounds, pauses under 0.3 s bridged (a word
    // boundary is still speaking; a pause between sentences is not).
    const std::int64_t bridge = 256LL * script.config.tick_hz * 3 / 10;  // Q8 ticks
    for (const LipSegment& s : script.segments) {
      if (s.viseme == Viseme::sil) continue;
      if (!speaking_.empty() && s.start - speaking_.back().second <= bridge) speaking_.back().second = s.end;
      else speaking_.push_back({s.start, s.end});
    }
  }

  bool speaking(Tick t) const override {
    const std::int64_t t8 = static_cast<std::int64_t>(t) * 256;
    const auto it = std::upper_bound(speaking_.begin(), speaking_.end(), t8,
                                     [](std::int64_t v, const auto& iv) { return v < iv.second; });
    return it != speaking_.end() && it->first <= t8;
  }

  bool head_at(Tick t, std::int16_t* out) const override {
    if (head_.empty() || t < 0) return false;
    const auto& h = head_[static_cast<std::size_t>(std::min<Tick>(t, static_cast<Tick>(head_.size()) - 1))];
    std::copy(h.begin(), h.end(), out);
    return true;
  }

  // The head's frames under the script's movements and the generated ones
  // (the gaze and the lips left out: they do not move it), for head_at.
  void learn_head(const Script& script, const std::vector<SourcedMovement>& generated) {
    std::vector<MovementSpec> plan;
    for (const auto* list : {&script.movements, &generated})
      for (const SourcedMovement& m : *list)
        if (m.spec.channel != Channel::gaze) plan.push_back(m.spec);
    std::stable_sort(plan.begin(), plan.end(), [](const MovementSpec& a, const MovementSpec& b) { return a.start < b.start; });
    auto engine = std::make_unique<firmware::AppEngine>();  // ~52 KiB: not on the stack
    if (!mien::ok(engine->configure(script.config))) return;
    HeadSink sink;
    firmware::ArrayPlanSource source(plan.data(), plan.size());
    if (!mien::ok(firmware::run_to_end(*engine, source, script.last_tick, sink).status)) return;  // dry_run says why
    head_ = std::move(sink.head);
  }

  bool next_nod(Tick t, HeadNod& out) const override {
    const auto it = std::lower_bound(nods_.begin(), nods_.end(), t, [](const HeadNod& n, Tick x) { return n.start < x; });
    if (it == nods_.end()) return false;
    out = *it;
    return true;
  }
  void set_nods(std::vector<HeadNod> nods) { nods_ = std::move(nods); }

  bool next_scripted(Channel c, Tick t, Tick& start, Tick& end) const override {
    // A channel's movements start and end one after another (paper §5.2),
    // so their ends are sorted too.
    const auto& v = spans_[index(c)];
    const auto it = std::upper_bound(v.begin(), v.end(), t, [](Tick x, const auto& span) { return x < span.second; });
    if (it == v.end()) return false;
    start = it->first;
    end = it->second;
    return true;
  }

 private:
  struct HeadSink final : hal::FrameSink {
    std::vector<std::array<std::int16_t, 3>> head;
    bool write(const Frame& f) override {
      head.push_back({f.value[index(Param::head_pitch)], f.value[index(Param::head_yaw)], f.value[index(Param::head_roll)]});
      return true;
    }
  };
  std::array<std::vector<std::pair<Tick, Tick>>, kChannelCount> spans_;
  std::vector<std::array<std::int16_t, 3>> head_;  // per tick: head_pitch, head_yaw, head_roll (Q14)
  std::vector<std::pair<std::int64_t, std::int64_t>> speaking_;  // Q8 ticks
  std::vector<HeadNod> nods_;  // by start
};

// The auto signals' nods (two movements each: down, then up past rest;
// script/src/signals.cpp), taken out of the script for the head drift to
// carry: key points in ticks and the two levels. A movement that does not
// pair up stays in the script as it is.
std::vector<HeadNod> take_nods(Script& script) {
  std::vector<HeadNod> nods;
  std::vector<SourcedMovement> kept;
  const auto& v = script.movements;
  std::ptrdiff_t first = -1;  // the nod's first part, waiting for its second
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].on_drift) {
      kept.push_back(v[i]);
      continue;
    }
    if (first >= 0) {
      const MovementSpec& a = v[static_cast<std::size_t>(first)].spec;
      const MovementSpec& b = v[i].spec;
      HeadNod n;
      n.start = a.start;
      n.lowest = a.start + a.onset;
      n.highest = b.start + b.onset;
      n.end = b.end;
      n.down = a.target[index(Param::head_pitch)];
      n.up = b.target[index(Param::head_pitch)];
      if (n.start < n.lowest && n.lowest < n.highest && n.highest < n.end && n.down < 0 && b.start >= a.end) {
        nods.push_back(n);
        first = -1;
        continue;
      }
      kept.push_back(v[static_cast<std::size_t>(first)]);
      kept.back().on_drift = false;
    }
    first = static_cast<std::ptrdiff_t>(i);
  }
  if (first >= 0) {
    kept.push_back(v[static_cast<std::size_t>(first)]);
    kept.back().on_drift = false;
  }
  if (!nods.empty()) {
    std::stable_sort(kept.begin(), kept.end(), [](const SourcedMovement& a, const SourcedMovement& b) { return a.spec.start < b.spec.start; });
    script.movements = std::move(kept);
  }
  return nods;
}

// A channel's movements must start one after another and end one after
// another (paper §5.2). The generators keep clear of the script's, so this
// drops nothing in practice; a generated movement that still breaks the
// rule against its neighbours is left out (never an error: the script is
// valid), and counted.
std::size_t drop_misfits(std::vector<SourcedMovement>& movements, const std::vector<bool>& generated) {
  std::vector<bool> keep(movements.size(), true);
  std::array<std::ptrdiff_t, kChannelCount> tail;
  tail.fill(-1);
  for (std::size_t i = 0; i < movements.size(); ++i) {
    const MovementSpec& m = movements[i].spec;
    std::ptrdiff_t& t = tail[index(m.channel)];
    if (t >= 0) {
      const MovementSpec& prev = movements[static_cast<std::size_t>(t)].spec;
      if (m.start == prev.start || m.end <= prev.end) {
        if (generated[i]) {
          keep[i] = false;
          continue;
        }
        // A scripted movement the generated one before it would nest: drop that
        // one, and look back at what it followed.
        keep[static_cast<std::size_t>(t)] = false;
        std::ptrdiff_t back = t - 1;
        while (back >= 0 && (!keep[static_cast<std::size_t>(back)] || movements[static_cast<std::size_t>(back)].spec.channel != m.channel)) --back;
        t = back;
        --i;  // check m again against it
        continue;
      }
    }
    t = static_cast<std::ptrdiff_t>(i);
  }
  std::size_t dropped = 0, w = 0;
  for (std::size_t i = 0; i < movements.size(); ++i) {
    if (keep[i]) movements[w++] = movements[i];
    else ++dropped;
  }
  movements.resize(w);
  return dropped;
}

// Whether a scripted movement, on any channel, moves the eyes.
bool scripts_eyes(const Script& script) {
  return std::any_of(script.movements.begin(), script.movements.end(), [](const SourcedMovement& m) {
    return m.spec.target[index(Param::eye_yaw)] != 0 || m.spec.target[index(Param::eye_pitch)] != 0;
  });
}

}  // namespace

void add_generated_movements(Script& script) {
  // The engine's reflex (docs/generators.md, "Eyes and head together")
  // wherever eye angles are directions in the world (CONFIG gaze_frame,
  // "world" by default): the script's and the idle gaze's alike, so they
  // mix, and the eyes at rest look straight ahead as the head moves. With
  // gaze_frame="head" a script's own eye angles keep the paper's rule, eyes
  // in the head, the idle gaze then compensating in pursuit steps; where the
  // gaze is the generators' only, the reflex still (the frames as before
  // gaze_frame existed).
  script.config.vor = script.gaze_in_world || (script.idle_motion && !scripts_eyes(script));
  if (!script.random_blinks && !script.idle_motion) return;
  // With idle motion the head drift carries the auto signals' nods: they
  // come back as part of its chain.
  std::vector<HeadNod> nods = script.idle_motion ? take_nods(script) : std::vector<HeadNod>{};
  const std::size_t nod_count = nods.size();
  ScriptContext context(script);
  context.set_nods(std::move(nods));
  GeneratorConfig config;
  config.vor = script.config.vor;
  config.blinks = script.random_blinks;
  config.idle_motion = script.idle_motion;
  config.seed = script.config.seed;
  config.tick_hz = script.config.tick_hz;
  config.end = script.last_tick + 1;
  for (const Tick d : script.config.dmin_offset) config.lookahead = std::max(config.lookahead, d);
  std::size_t carried = 0;
  const auto generate = [&] {
    Generators generators;
    generators.configure(config, context);
    carried = 0;
    std::vector<SourcedMovement> generated;
    for (MovementSpec m; generators.next(m);) {
      SourcedMovement s;
      s.spec = m;
      s.at = {0, 0};  // generated: no line in the script
      generated.push_back(s);
    }
    carried = generators.nods_carried();
    return generated;
  };
  std::vector<SourcedMovement> generated = generate();
  if (script.idle_motion && !config.vor) {
    // Twice: the head (drift, nods, scripted turns) as the first pass moves
    // it, then the gaze again counter-rotating against it. The head's
    // generator draws the same movements both times (a stream of its own,
    // blind to the gaze).
    context.learn_head(script, generated);
    generated = generate();
  }
  merge_generated(script, generated);
  if (carried < nod_count)
    script.notes.push_back(std::to_string(nod_count - carried) + " nod" + (nod_count - carried == 1 ? "" : "s") +
                           " of the auto signals dropped: no room on the head's drift beside the script's head movements");
}

void merge_generated(Script& script, const std::vector<SourcedMovement>& generated) {
  merge_movements(script, generated);
  std::vector<bool> is_generated;
  is_generated.reserve(script.movements.size());
  for (const SourcedMovement& m : script.movements) is_generated.push_back(m.at.line == 0);
  const std::size_t dropped = drop_misfits(script.movements, is_generated);
  if (dropped > 0)
    script.notes.push_back(std::to_string(dropped) + " generated movement" + (dropped == 1 ? "" : "s") +
                           " dropped: no room beside the script's own on its channel");
}

}  // namespace mien::compose
