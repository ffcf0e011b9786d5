#include "plans.hpp"

#include "mien/engine/frame_hash.hpp"
#include "mien/engine/generators.hpp"
#include "mien/engine/rng.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/number_text.hpp"

namespace mien::plans {
namespace {

constexpr std::size_t kMaxMovements = 192;
constexpr std::size_t kMaxSegments = 160;

struct Plan {
  const char* name;
  EngineConfig config;
  MovementSpec movements[kMaxMovements];
  std::size_t count;
  LipSegment segments[kMaxSegments];
  std::size_t segment_count;
  Tick last;
};

class HashSink final : public hal::FrameSink {
 public:
  bool write(const Frame& f) override {
    hasher.add(f);
    return true;
  }
  FrameHasher hasher;
};

// Static storage: the M4 image has no heap, and its stack stays small.
Engine<> g_engine;
Plan g_plan;

q14_storage q(std::int32_t milli) { return static_cast<q14_storage>((milli * kOne + (milli < 0 ? -500 : 500)) / 1000); }

void add(Plan& p, Channel c, Tick start, Tick len, Tick on, Tick off, Param a, std::int32_t va, Param b = Param::masseter,
         std::int32_t vb = 0) {
  MovementSpec& m = p.movements[p.count++];
  m = MovementSpec{};
  m.channel = c;
  m.start = start;
  m.end = start + len;
  m.onset = on;
  m.offset = off;
  m.target[index(a)] = q(va);
  if (vb != 0) m.target[index(b)] = q(vb);
  if (m.end > p.last) p.last = m.end;
}

void figure5(Plan& p) {
  p.name = "figure5";
  add(p, Channel::emotion, 100, 500, 100, 200, Param::masseter, 800);
  add(p, Channel::emotion, 300, 700, 150, 200, Param::masseter, 500);
}

void figure6(Plan& p) {
  p.name = "figure6-priority";
  p.config.resolution = Resolution::paper;  // the paper's figure, the paper's rule
  add(p, Channel::emotion, 0, 1200, 100, 100, Param::zygomatic_major_l, 800, Param::zygomatic_major_r, 800);
  add(p, Channel::speech, 300, 300, 100, 100, Param::orbicularis_oris_funneler, 1000);
}

void signed_heads(Plan& p) {
  p.name = "signed-head-gaze";
  add(p, Channel::head, 0, 600, 100, 100, Param::head_yaw, -800, Param::head_pitch, 200);
  add(p, Channel::head, 300, 400, 100, 100, Param::head_yaw, 900, Param::head_pitch, -300);
  add(p, Channel::gaze, 0, 800, 50, 50, Param::eye_yaw, 400, Param::head_yaw, 300);
}

// Every channel, every parameter, overlapping chains: the dense case.
void dense(Plan& p, std::uint64_t seed, const char* name) {
  p.name = name;
  Pcg32 rng(seed);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    Tick start = static_cast<Tick>(rng.below(40));
    Tick prev_end = 0;
    for (int i = 0; i < 12; ++i) {
      MovementSpec& m = p.movements[p.count++];
      m = MovementSpec{};
      m.channel = static_cast<Channel>(c);
      m.start = start;
      Tick len = 40 + static_cast<Tick>(rng.below(200));
      if (m.start + len <= prev_end) len = prev_end - m.start + 1 + static_cast<Tick>(rng.below(40));
      m.end = m.start + len;
      m.onset = static_cast<Tick>(rng.below(static_cast<std::uint32_t>(len / 2 + 1)));
      m.offset = static_cast<Tick>(rng.below(static_cast<std::uint32_t>(len - m.onset + 1)));
      for (std::size_t k = 0; k < kParamCount; ++k) {
        const auto v = static_cast<std::int32_t>(rng.below(kOne + 1));
        m.target[k] = static_cast<q14_storage>(is_signed(k) && (rng.next() & 1u) ? -v : v);
      }
      prev_end = m.end;
      if (m.end > p.last) p.last = m.end;
      start += 12 + static_cast<Tick>(rng.below(static_cast<std::uint32_t>(len)));
    }
  }
}

// Speech: three utterances of pseudo-random visemes with sub-tick
// boundaries, a smile that the funneler blocks, a nod.
void speech(Plan& p) {
  p.name = "speech-smile";
  Pcg32 rng(5);
  std::int32_t t = 20 * 256;
  for (std::uint16_t u = 0; u < 3; ++u) {
    const std::size_t n = 30 + rng.below(20);
    for (std::size_t i = 0; i < n; ++i) {
      LipSegment& s = p.segments[p.segment_count++];
      s.start = t;
      s.end = t + static_cast<std::int32_t>(5 * 256 + rng.below(15 * 256));
      s.viseme = i == 0 || i + 1 == n ? Viseme::sil : static_cast<Viseme>(rng.below(kVisemeCount));
      s.reduced = rng.below(4) == 0;
      s.utterance = u;
      t = s.end;
    }
    t += 50 * 256;
  }
  add(p, Channel::emotion, 0, t / 256 + 100, 100, 100, Param::zygomatic_major_l, 900, Param::zygomatic_major_r, 900);
  add(p, Channel::head, 200, 300, 80, 120, Param::head_pitch, 250);
}

// The generators (blinks, idle gaze, head drift) over a speaking plan:
// their code runs on every architecture, seeded the same.
class PlanSpeech final : public PlanContext {
 public:
  explicit PlanSpeech(const Plan& p) : plan_(p) {}
  bool speaking(Tick t) const override {
    for (std::size_t i = 0; i < plan_.segment_count; ++i) {
      const LipSegment& s = plan_.segments[i];
      if (s.viseme != Viseme::sil && s.start <= t * 256 && t * 256 < s.end) return true;
    }
    return false;
  }
  bool next_scripted(Channel c, Tick t, Tick& start, Tick& end) const override {
    for (std::size_t i = 0; i < plan_.count; ++i) {
      const MovementSpec& m = plan_.movements[i];
      if (m.channel == c && m.end > t) {
        start = m.start;
        end = m.end;
        return true;
      }
    }
    return false;
  }

 private:
  const Plan& plan_;
};

Generators g_generators;
Plan g_scripted;

void generated(Plan& p) {
  speech(p);
  p.name = "generators-speech";
  add(p, Channel::gaze, 900, 200, 30, 30, Param::eye_yaw, -600);  // a scripted look the idle gaze yields to
  g_scripted = p;  // the context reads the scripted movements only
  PlanSpeech context(g_scripted);
  GeneratorConfig config;
  config.seed = 2026;
  config.tick_hz = 100;
  config.end = p.last + 1;
  g_generators.configure(config, context);
  for (MovementSpec m; p.count < kMaxMovements && g_generators.next(m);) {
    p.movements[p.count++] = m;
    if (m.end > p.last) p.last = m.end;
  }
}

// Sorted by start for the feeder; stable, so per-channel order holds
// (insertion sort: no library).
void sort_by_start(Plan& p) {
  for (std::size_t i = 1; i < p.count; ++i)
    for (std::size_t j = i; j > 0 && p.movements[j - 1].start > p.movements[j].start; --j) {
      const MovementSpec t = p.movements[j];
      p.movements[j] = p.movements[j - 1];
      p.movements[j - 1] = t;
    }
}

void append(char*& out, std::string_view s) {
  for (const char c : s) *out++ = c;
}

}  // namespace

int run_all(void (*write)(const char*)) {
  int failures = 0;
  for (int which = 0; which < 8; ++which) {
    Plan& p = g_plan;
    p.count = 0;
    p.segment_count = 0;
    p.last = 0;
    p.config = EngineConfig::at_rate(100);
    switch (which) {
      case 0: figure5(p); break;
      case 1: figure6(p); break;
      case 2: signed_heads(p); break;
      case 3: dense(p, 7, "dense-7"); break;
      case 4: dense(p, 99, "dense-99"); break;
      case 5: speech(p); break;
      case 7: generated(p); break;
      default:
        dense(p, 2024, "dense-2024-emotion-first");
        p.config.priority = {Channel::emotion, Channel::head, Channel::gaze, Channel::speech, Channel::manipulator,
                             Channel::conversational};
        p.config.dmin_offset[index(Param::zygomatic_major_l)] = 50;
        break;
    }
    sort_by_start(p);
    HashSink sink;
    firmware::RunResult r;
    if (!ok(g_engine.configure(p.config))) r.status = Status::invalid_config;
    else {
      firmware::ArrayPlanSource source(p.movements, p.count, p.segments, p.segment_count);
      r = firmware::run_to_end(g_engine, source, p.last, sink);
    }
    char line[96];
    char* out = line;
    append(out, p.name);
    append(out, " ");
    if (ok(r.status) && r.frames == p.last + 1) {
      append(out, hal::to_hex(sink.hasher.value(), 16).view());
    } else {
      append(out, "FAILED ");
      append(out, status_name(r.status));
      ++failures;
    }
    append(out, "\n");
    *out = '\0';
    write(line);
  }
  return failures;
}

}  // namespace mien::plans
