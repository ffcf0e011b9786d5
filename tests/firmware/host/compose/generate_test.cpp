// The generators' front-end (firmware/host/compose/src/generate.cpp): a
// generated movement that cannot fit beside the script's own is dropped and
// counted in a note (printed by --verbose), never an error; a nod of the
// auto signals the head drift has no room for likewise; no diagnostic names
// line 0.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mien/compose/generate.hpp"
#include "mien/compose/session.hpp"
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

// The engine's reflex (EngineConfig::vor) where the gaze is the generators'
// only; a script that moves the eyes itself keeps the paper's eye angles (in
// the head) and the idle gaze's pursuit steps; idle motion off, none.
TEST(Generate, TheEnginesReflexOnlyWhereTheGazeIsGenerated) {
  const std::string head = R"(<HEAD time="0.5" duration="3" yaw="0.1"/>)";
  for (const auto& [xml, vor] : {std::pair<std::string, bool>{head, true},
                                 {head + R"(<GAZE time="4" duration="1" yaw="0.2"/>)", false},
                                 {R"(<CONFIG idle_motion="off"/>)" + head, false}}) {
    LoadedScript out;
    std::string err;
    ASSERT_EQ(load(xml, out, err), 0) << err;
    EXPECT_EQ(out.script.config.vor, vor) << xml;
  }
}

}  // namespace
}  // namespace mien::compose
