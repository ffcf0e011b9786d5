// The generators' front-end (firmware/host/compose/src/generate.cpp): a
// generated movement that cannot fit beside the script's own is dropped and
// counted in a note (printed by --verbose), never an error; a nod of the
// auto signals the head drift has no room for likewise; no diagnostic names
// line 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mien/compose/generate.hpp"
#include "mien/compose/session.hpp"
#include "mien/hal/frame_sink.hpp"
#include "scratch.hpp"

namespace mien::compose {
namespace {

script::SourcedMovement movement(Channel c, Tick start, Tick end, int line) {
  script::SourcedMovement m;
  m.spec.channel = c;
  m.spec.start = start;
  m.spec.end = end;
  m.spec.onset = 1;
  m.spec.offset = 1;
  m.spec.target[index(Param::eye_yaw)] = 1000;
  m.at = {line, 1};
  return m;
}

// Three generated movements break the gaze channel's order against the
// scripted one (100..200): one starts in its tick, one nests inside it, one
// would nest it; the fourth fits and stays.
TEST(Generate, MisfitsAreDroppedAndCounted) {
  script::Script s;
  s.movements.push_back(movement(Channel::gaze, 100, 200, 3));
  const std::vector<script::SourcedMovement> generated = {
      movement(Channel::gaze, 50, 250, 0), movement(Channel::gaze, 100, 260, 0), movement(Channel::gaze, 120, 180, 0),
      movement(Channel::gaze, 300, 400, 0)};
  merge_generated(s, generated);
  ASSERT_EQ(s.movements.size(), 2u);
  EXPECT_EQ(s.movements[0].at.line, 3);
  EXPECT_EQ(s.movements[1].spec.start, 300);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_EQ(s.notes[0], "3 generated movements dropped: no room beside the script's own on its channel");
  std::ostringstream err;
  print_notes("a.xml", s, err);
  EXPECT_EQ(err.str(), "a.xml: note: 3 generated movements dropped: no room beside the script's own on its channel\n");
}

// A file of the test's own: ctest runs each test case as a process of its
// own, in parallel, so a path shared by two cases lets one read the other's
// script (ANodTheDriftCannotCarry... failed so, loading the busy script of
// NoDiagnosticNamesLineZero written between its write and its read).
int load(const std::string& xml, LoadedScript& out, std::string& err) {
  const std::string path = test::scratch_path("generate.xml");
  std::ofstream(path) << xml;
  std::ostringstream e;
  set_verbose(true);
  const int code = load_for_run(path, {}, out, e);
  set_verbose(false);
  std::remove(path.c_str());
  err = e.str();
  return code;
}

// An exclamation always nods; a scripted head turn 0.05 s after the nod
// leaves the drift no room to carry it (the drift is back at rest 0.15 s
// before a scripted head movement): the nod is dropped and counted.
TEST(Generate, ANodTheDriftCannotCarryIsDroppedWithANote) {
  const std::string speech = R"(<PHONEME time="0.5" text="That is wonderful!"/>)";
  LoadedScript off;
  std::string err;
  ASSERT_EQ(load(R"(<CONFIG random_blinks="off" idle_motion="off"/>)" + speech, off, err), 0) << err;
  Tick nod_end = -1;
  for (const auto& m : off.script.movements)
    if (m.spec.channel == Channel::head) nod_end = m.spec.end;
  ASSERT_GT(nod_end, 0) << "the exclamation nods";
  const std::string turn = "<HEAD time=\"" + std::to_string((nod_end + 5) / 100.0) +
                           "\" duration=\"1\" type=\"tilt\" intensity=\"0.3\"/>";
  LoadedScript on;
  ASSERT_EQ(load(speech + turn, on, err), 0) << err;
  EXPECT_NE(err.find(": note: 1 nod of the auto signals dropped"), std::string::npos) << err;
  EXPECT_EQ(err.find(":0:"), std::string::npos) << err;
  // The head stays valid and smooth: the tilt plays, nothing nods.
  for (const auto& m : on.script.movements) {
    if (m.spec.channel == Channel::head) {
      EXPECT_GE(m.spec.target[index(Param::head_pitch)], -820) << m.spec.start;
    }
  }
}

// Scripts that keep every channel busy, with the generators on: whatever
// the front-end says (errors, warnings, notes) names a line of the file or
// none, never line 0.
TEST(Generate, NoDiagnosticNamesLineZero) {
  std::string busy;
  for (int i = 0; i < 60; ++i) {
    const std::string t = std::to_string(i * 0.5);
    busy += "<BLINK time=\"" + t + "\" duration=\"0.6\"/>\n";
    busy += "<GAZE time=\"" + t + "\" duration=\"0.6\" yaw=\"0.2\"/>\n";
    busy += "<HEAD time=\"" + t + "\" duration=\"0.6\" type=\"nod\"/>\n";
  }
  for (const std::string& xml : {busy, busy + R"(<PHONEME time="1" text="Oh! Really? Yes, we did it, and it went well."/>)",
                                 std::string(R"(<GAZE time="0" duration="8" yaw="0.1"/><HEAD time="0" duration="8" yaw="0.1"/><PHONEME time="0.3" text="Well! Is it? It is."/>)")}) {
    LoadedScript out;
    std::string err;
    load(xml, out, err);
    EXPECT_EQ(err.find(":0:"), std::string::npos) << err;
  }
}

// The engine's reflex (EngineConfig::vor): on wherever eye angles are
// directions in the world, the default (CONFIG gaze_frame="world"), with or
// without scripted gaze or idle motion; gaze_frame="head" keeps the rule
// before it: the reflex only where the gaze is the generators' alone.
TEST(Generate, TheEnginesReflexWhereverGazeIsInTheWorld) {
  const std::string head = R"(<HEAD time="0.5" duration="3" yaw="0.1"/>)";
  const std::string gaze = R"(<GAZE time="4" duration="1" yaw="0.2"/>)";
  const std::string in_head = R"(<CONFIG gaze_frame="head"/>)";
  for (const auto& [xml, vor] : {std::pair<std::string, bool>{head, true},
                                 {head + gaze, true},
                                 {R"(<CONFIG idle_motion="off"/>)" + head, true},
                                 {R"(<CONFIG random_blinks="off" idle_motion="off" gaze_frame="world"/>)" + head + gaze, true},
                                 {in_head + head, true},
                                 {in_head + head + gaze, false},
                                 {R"(<CONFIG idle_motion="off" gaze_frame="head"/>)" + head, false}}) {
    LoadedScript out;
    std::string err;
    ASSERT_EQ(load(xml, out, err), 0) << err;
    EXPECT_EQ(out.script.config.vor, vor) << xml;
  }
}

class FrameCapture final : public hal::FrameSink {
 public:
  bool write(const Frame& f) override {
    frames.push_back(f);
    return true;
  }
  std::vector<Frame> frames;
};

std::vector<Frame> frames_of(const std::string& xml) {
  LoadedScript out;
  std::string err;
  EXPECT_EQ(load(xml, out, err), 0) << err;
  FrameCapture sink;
  EXPECT_EQ(play(out.script, sink).status, Status::ok);
  return sink.frames;
}

// World gaze in degrees (limits.hpp: eye yaw and head yaw 40° a unit, eye
// pitch 30°, head pitch 40°).
double world_yaw(const Frame& f) {
  return (f.value[index(Param::eye_yaw)] + f.value[index(Param::head_yaw)]) * 40.0 / kOne;
}
double world_pitch(const Frame& f) {
  return (f.value[index(Param::eye_pitch)] * 30.0 + f.value[index(Param::head_pitch)] * 40.0) / kOne;
}

// A scripted GAZE is where the face looks in the world: held while a
// scripted nod and a head turn run, eye + head stays on it (within the Q14
// rounding); with gaze_frame="head" the eyes hold still in the head and the
// gaze slides with it (the paper's rule).
TEST(Generate, AScriptedGazeStaysOnItsTargetWhileTheHeadMoves) {
  const std::string tags = R"(<GAZE time="0.5" duration="6" yaw="0.3" pitch="0.1" onset="0.1" offset="0.2"/>
<HEAD type="nod" time="2" duration="0.6"/>
<HEAD time="3.5" duration="2" yaw="0.2" pitch="-0.1"/>)";
  const std::string config = R"(<CONFIG random_blinks="off" idle_motion="off" auto_signals="off")";
  const std::vector<Frame> world = frames_of(config + "/>" + tags);
  const std::vector<Frame> in_head = frames_of(config + R"( gaze_frame="head"/>)" + tags);
  ASSERT_GE(world.size(), 600u);
  ASSERT_EQ(world.size(), in_head.size());
  double off = 0, slid = 0, head = 0;
  for (std::size_t k = 70; k < 630; ++k) {  // the GAZE's hold: 0.6 s .. 6.3 s
    off = std::max(off, std::hypot(world_yaw(world[k]) - 12, world_pitch(world[k]) - 3));
    slid = std::max(slid, std::hypot(world_yaw(in_head[k]) - 12, world_pitch(in_head[k]) - 3));
    head = std::max(head, std::hypot(world[k].value[index(Param::head_yaw)] * 40.0 / kOne,
                                     world[k].value[index(Param::head_pitch)] * 40.0 / kOne));
    ASSERT_LE(std::abs(in_head[k].value[index(Param::eye_yaw)] - std::lround(0.3 * kOne)), 1) << k;  // still in the head
  }
  std::printf("a GAZE at (12 deg, 3 deg) held while the head turns up to %.2f deg: world gaze off it by %.4f deg at most "
              "(gaze_frame=\"head\": %.2f deg)\n", head, off, slid);
  EXPECT_GT(head, 8.0) << "the test's head moves";
  EXPECT_GT(slid, 0.9 * head) << "in the head, the gaze slides with it";
  EXPECT_LT(off, 0.01) << "in the world, eye + head stays on the target";
}

// The retinal slip (°/s of world gaze over half-second windows within the
// scripted gaze's holds, as Generators.EyesCounterRotateAsTheHeadMoves
// measures it) of a minute of scripted fixations, one every 6 s, with the
// idle head drift and a scripted nod in each, and the idle gaze between.
TEST(Generate, RetinalSlipOfScriptedGazeWithHeadMotion) {
  std::string tags;
  for (int i = 0; i < 10; ++i) {
    const std::string t = std::to_string(6 * i) + ".5";
    tags += "<GAZE time=\"" + t + "\" duration=\"4\" yaw=\"" + (i % 2 ? "-0.2" : "0.2") +
            "\" pitch=\"0.05\" onset=\"0.1\" offset=\"0.2\"/>\n";
    tags += "<HEAD type=\"nod\" time=\"" + std::to_string(6 * i + 2) + "\" duration=\"0.6\"/>\n";
  }
  const std::string config = R"(<CONFIG seed="3" random_blinks="off" auto_signals="off")";
  double slip[2]{}, head_speed = 0;
  for (int f = 0; f < 2; ++f) {
    const std::vector<Frame> v = frames_of(config + (f == 0 ? "/>" : R"( gaze_frame="head"/>)") + tags);
    ASSERT_GE(v.size(), 5830u);
    double world = 0, moved = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < 10; ++i)
      for (std::size_t k = 600 * i + 70; k + 50 < 600 * i + 430; ++k) {  // 0.7 s .. 4.3 s of each: the hold
        world += std::hypot(world_yaw(v[k + 50]) - world_yaw(v[k]), world_pitch(v[k + 50]) - world_pitch(v[k])) * 2;
        moved += std::hypot(v[k + 50].value[index(Param::head_yaw)] - v[k].value[index(Param::head_yaw)],
                            v[k + 50].value[index(Param::head_pitch)] - v[k].value[index(Param::head_pitch)]) * 80.0 / kOne;
        ++n;
      }
    slip[f] = world / static_cast<double>(n);
    head_speed = moved / static_cast<double>(n);
  }
  std::printf("retinal slip over scripted fixations (the head moving %.3f deg/s): %.3f deg/s with gaze in the world, "
              "%.3f with gaze_frame=\"head\"\n", head_speed, slip[0], slip[1]);
  EXPECT_GT(slip[1], 0.5 * head_speed) << "in the head, the gaze slides with it";
  EXPECT_LT(slip[0], 0.04) << "the engine's counter-rotation every tick";
}

}  // namespace
}  // namespace mien::compose
