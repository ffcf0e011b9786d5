// A narration with every generator on (examples/paragraph.xml, 40 s): the
// head drift carries the auto signals' nods (docs/generators.md), so the
// head never stops and never snaps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mien/compose/session.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "scratch.hpp"

namespace mien::compose {
namespace {

constexpr Param kHead[3] = {Param::head_pitch, Param::head_yaw, Param::head_roll};

struct Played {
  LoadedScript loaded;
  std::vector<Frame> frames;
};

Played run_file(const std::string& path) {
  Played r;
  std::ostringstream err;
  EXPECT_EQ(load_for_run(path, {}, r.loaded, err), firmware::kExitOk) << err.str();
  hal::MemoryFrameSink sink;
  EXPECT_EQ(play(r.loaded.script, sink).status, Status::ok);
  r.frames = std::move(sink.frames);
  return r;
}

// The narration with the generators off: the nods as the auto signals make
// them (the signals' stream is the same with them on).
std::string with_generators_off(const std::string& path) {
  std::ifstream in(path);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string config = "<CONFIG tick_hz=\"100\"/>";
  const auto at = xml.find(config);
  EXPECT_NE(at, std::string::npos);
  xml.replace(at, config.size(), R"(<CONFIG tick_hz="100" random_blinks="off" idle_motion="off"/>)");
  const std::string out = test::scratch_path("narration_off.xml");
  std::ofstream(out) << xml;
  return out;
}

TEST(Narration, HeadDriftCarriesTheNods) {
  const std::string path = MIEN_EXAMPLES "/paragraph.xml";
  const Played off = run_file(with_generators_off(path));
  const Played on = run_file(path);
  EXPECT_TRUE(on.loaded.script.notes.empty()) << on.loaded.script.notes.front();
  // The nods' lowest points (their first movement's apex) without the drift.
  std::vector<std::pair<Tick, Tick>> nods;  // start, lowest
  for (const auto& m : off.loaded.script.movements)
    if (m.spec.channel == Channel::head && m.spec.target[index(Param::head_pitch)] < 0)
      nods.push_back({m.spec.start, m.spec.start + m.spec.onset});
  ASSERT_GE(nods.size(), 8u);
  const auto& f = on.frames;
  const auto v = [&](Tick t, Param p) { return f.at(static_cast<std::size_t>(t)).value[index(p)] / 16384.0; };
  std::size_t seen = 0, off_rest = 0;
  for (const auto& [start, lowest] : nods) {
    // The nod shows (the head goes down by 0.03 or more from where it was)
    // and the drift goes on beneath it: yaw or roll off rest at its lowest.
    seen += v(start, Param::head_pitch) - v(lowest, Param::head_pitch) >= 0.03;
    off_rest += std::fabs(v(lowest, Param::head_yaw)) > 0.005 || std::fabs(v(lowest, Param::head_roll)) > 0.005;
  }
  // Steps per tick across the channels, and how often the head is still.
  double largest = 0;
  std::size_t still = 0, speaking = 0, still_speaking = 0;
  for (std::size_t k = 1; k < f.size(); ++k) {
    int moving = 0;
    for (Param p : kHead) {
      const int d = std::abs(f[k].value[index(p)] - f[k - 1].value[index(p)]);
      largest = std::max(largest, d / 16384.0);
      moving = std::max(moving, d);
    }
    still += moving <= 1;
    const bool talk = std::any_of(on.loaded.script.segments.begin(), on.loaded.script.segments.end(), [&](const LipSegment& s) {
      return s.viseme != Viseme::sil && s.start <= static_cast<std::int64_t>(k) * 256 && static_cast<std::int64_t>(k) * 256 < s.end;
    });
    speaking += talk;
    still_speaking += talk && moving <= 1;
  }
  std::printf("narration: %zu nods, %zu seen on the drift, %zu with the drift off rest beneath; largest head step %.4f per "
              "tick; head still in %.1f %% of frames (%.1f %% of the speaking ones)\n",
              nods.size(), seen, off_rest, largest, 100.0 * static_cast<double>(still) / static_cast<double>(f.size() - 1),
              100.0 * static_cast<double>(still_speaking) / static_cast<double>(speaking));
  EXPECT_EQ(seen, nods.size());
  EXPECT_GE(off_rest * 10, nods.size() * 8) << "the drift goes on through 8 in 10 nods or more";
  EXPECT_LE(largest, 0.02);
  EXPECT_LT(static_cast<double>(still_speaking), 0.30 * static_cast<double>(speaking));
  // The last frame is a face at rest.
  for (Param p : kHead) EXPECT_LE(std::fabs(f.back().value[index(p)] / 16384.0), 0.01);
}

// Scripts end at rest: over 60 seeds of one sentence with every generator
// on, the last frame has no parameter above 0.01 (eyes open, gaze and head
// centred).
TEST(Narration, LastFrameAtRestOver60Seeds) {
  int off = 0;
  for (int seed = 0; seed < 60; ++seed) {
    const std::string path = test::scratch_path("seed.xml");
    std::ofstream(path) << "<CONFIG seed=\"" << seed
                        << "\"/><PHONEME time=\"0\" text=\"We finished the whole project last week, and it went well.\"/>";
    const Played r = run_file(path);
    ASSERT_FALSE(r.frames.empty());
    int worst = 0;
    for (std::size_t p = 0; p < kParamCount; ++p) worst = std::max(worst, std::abs(static_cast<int>(r.frames.back().value[p])));
    off += worst > 164;  // 0.01
  }
  EXPECT_EQ(off, 0) << "of 60 seeds, last frames not at rest";
}

}  // namespace
}  // namespace mien::compose
