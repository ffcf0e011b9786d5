// mien export: the ARKit mapping, Live Link Face CSV, ARKit JSON and Oculus
// visemes from real frames (a script with speech, a smile and a blink).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/play_markup.hpp"
#include "engine_harness.hpp"
#include "mien/exporter/arkit.hpp"
#include "mien/exporter/formats.hpp"
#include "mien/exporter/mapping.hpp"
#include "mien/exporter/oculus.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"

namespace mien {
namespace {

// Live Link Face's CSV header, written out independently of the exporter.
const char* const kLiveLinkHeader =
    "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,EyeLookUpLeft,EyeSquintLeft,"
    "EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,EyeLookOutRight,EyeLookUpRight,EyeSquintRight,"
    "EyeWideRight,JawForward,JawRight,JawLeft,JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,MouthLeft,"
    "MouthSmileLeft,MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,"
    "MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,MouthShrugUpper,"
    "MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,MouthUpperUpLeft,MouthUpperUpRight,"
    "BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,CheekSquintLeft,"
    "CheekSquintRight,NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,"
    "LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll";

using testing::Take;
Take play(const std::string& markup) { return testing::play_markup("export.xml", markup); }

const Take& take() {
  static const Take t = play(
      "<PHONEME time=\"0.3\" phones=\"m:90 aa:160 b:90 i::120 _:200 p:90 u::180 f:100 a:150\"/>\n"
      "<MOVEMENT channel=\"emotion\" time=\"1.5\" duration=\"1.2\" zygomatic_major_l=\"0.7\" zygomatic_major_r=\"0.5\"/>\n"
      "<MOVEMENT channel=\"conversational\" time=\"1.6\" duration=\"0.3\" onset=\"0.1\" offset=\"0.1\" "
      "orbicularis_oculi_palpebralis_l=\"1\"/>\n"
      "<MOVEMENT channel=\"gaze\" time=\"0.5\" duration=\"1\" eye_yaw=\"0.5\" eye_pitch=\"-0.3\"/>\n"
      "<MOVEMENT channel=\"head\" time=\"0.5\" duration=\"1.5\" head_yaw=\"-0.4\"/>\n");
  return t;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

double seconds_of_timecode(const std::string& tc, int hz) {
  // HH:MM:SS:FF.mmm
  const auto parts = split(tc, ':');
  EXPECT_EQ(parts.size(), 4u) << tc;
  if (parts.size() != 4) return -1;
  EXPECT_EQ(parts[3].substr(parts[3].size() - 4), ".000") << tc;
  return std::stoi(parts[0]) * 3600.0 + std::stoi(parts[1]) * 60.0 + std::stoi(parts[2]) + std::stoi(parts[3]) / double(hz);
}

std::size_t column(const std::string& name) {
  const auto names = split(kLiveLinkHeader, ',');
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

TEST(LiveLinkCsv, HeaderRowsAndTimecodes) {
  const Take& t = take();
  const std::string csv = exporter::livelink_csv(t.frames, t.script.config.tick_hz);
  const auto lines = split(csv, '\n');
  ASSERT_EQ(lines.back(), "");  // ends with a newline
  ASSERT_EQ(lines.size(), t.frames.size() + 2);
  EXPECT_EQ(lines[0], kLiveLinkHeader);
  EXPECT_EQ(split(lines[0], ',').size(), 63u);
  double previous = -1;
  for (std::size_t k = 1; k + 1 < lines.size(); ++k) {
    const auto cells = split(lines[k], ',');
    ASSERT_EQ(cells.size(), 63u) << "row " << k;  // Timecode, BlendShapeCount, 61 values
    EXPECT_EQ(cells[1], "61");
    const double s = seconds_of_timecode(cells[0], t.script.config.tick_hz);
    EXPECT_GT(s, previous) << cells[0];
    EXPECT_NEAR(s, static_cast<double>(k - 1) / 100.0, 1e-9);
    previous = s;
    for (std::size_t c = 2; c < 54; ++c) {
      const double w = std::stod(cells[c]);
      EXPECT_GE(w, 0.0);
      EXPECT_LE(w, 1.0);
    }
  }
}

TEST(LiveLinkCsv, BlendshapesFollowTheirMuscles) {
  const Take& t = take();
  const auto lines = split(exporter::livelink_csv(t.frames, 100), '\n');
  double max_jaw = 0, max_blink = 0, max_smile = 0, min_look_out = 0;
  for (std::size_t k = 0; k < t.frames.size(); ++k) {
    const auto cells = split(lines[k + 1], ',');
    const Frame& f = t.frames[k];
    const double jaw = std::stod(cells[column("JawOpen")]);
    const double blink = std::stod(cells[column("EyeBlinkLeft")]);
    const double smile = std::stod(cells[column("MouthSmileLeft")]);
    EXPECT_NEAR(jaw, exporter::param_value(f, Param::masseter), 1e-6) << k;
    EXPECT_NEAR(blink, exporter::param_value(f, Param::orbicularis_oculi_palpebralis_l), 1e-6) << k;
    EXPECT_NEAR(smile, exporter::param_value(f, Param::zygomatic_major_l), 1e-6) << k;
    EXPECT_NEAR(std::stod(cells[column("MouthSmileRight")]), exporter::param_value(f, Param::zygomatic_major_r), 1e-6);
    EXPECT_NEAR(std::stod(cells[column("HeadYaw")]),
                exporter::param_value(f, Param::head_yaw) * exporter::kHeadYawFullScaleRad, 1e-6);
    EXPECT_NEAR(std::stod(cells[column("EyeLookOutLeft")]),
                std::clamp(exporter::param_value(f, Param::eye_yaw), 0.0, 1.0), 1e-6);
    EXPECT_NEAR(std::stod(cells[column("EyeLookDownLeft")]),
                std::clamp(-exporter::param_value(f, Param::eye_pitch), 0.0, 1.0), 1e-6);
    max_jaw = std::max(max_jaw, jaw);
    max_blink = std::max(max_blink, blink);
    max_smile = std::max(max_smile, smile);
    min_look_out = std::max(min_look_out, std::stod(cells[column("EyeLookOutLeft")]));
  }
  // The take moves each of them (the comparisons above are not all zeros).
  EXPECT_GT(max_jaw, 0.5);
  EXPECT_GT(max_blink, 0.9);
  EXPECT_GT(max_smile, 0.5);
  EXPECT_GT(min_look_out, 0.3);
}

TEST(LiveLinkCsv, MouthCloseIsTheCorrectiveForClosedLips) {
  Frame f;
  f.value[index(Param::masseter)] = 8192;                   // jaw half open
  f.value[index(Param::orbicularis_oris_pressor)] = 16384;  // lips pressed together
  const exporter::ArkitFrame a = exporter::to_arkit(f, 100);
  EXPECT_FLOAT_EQ(a.weight[exporter::arkit_index("jawOpen")], 0.5f);
  EXPECT_FLOAT_EQ(a.weight[exporter::arkit_index("mouthClose")], 0.5f);
  f.value[index(Param::orbicularis_oris_pressor)] = 0;
  EXPECT_FLOAT_EQ(exporter::to_arkit(f, 100).weight[exporter::arkit_index("mouthClose")], 0.0f);
}

TEST(ArkitJson, OneObjectPerFrameWithAllCamelCaseNames) {
  const Take& t = take();
  const std::string json = exporter::arkit_json(t.frames, 100);
  std::size_t frames = 0;
  for (std::size_t p = json.find("{\"time\":"); p != std::string::npos; p = json.find("{\"time\":", p + 1)) ++frames;
  EXPECT_EQ(frames, t.frames.size());
  for (std::size_t i = 0; i < exporter::kBlendshapeCount; ++i) {
    const std::string key = "\"" + std::string(exporter::arkit_name(i)) + "\":";
    std::size_t n = 0;
    for (std::size_t p = json.find(key); p != std::string::npos; p = json.find(key, p + 1)) ++n;
    EXPECT_EQ(n, t.frames.size()) << key;
  }
}

TEST(OculusVisemes, PpAtBilabialsSilAtRestAndRowsSumToOne) {
  const Take& t = take();
  int bilabials = 0;
  for (const auto& s : t.speech.utterances.at(0).segments) {
    const auto k = static_cast<std::size_t>(std::lround((s.start_s + s.end_s) / 2 * 100));
    const auto w = exporter::oculus_visemes(t.frames.at(k));
    const auto best = static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
    if (s.phoneme == "m" || s.phoneme == "b" || s.phoneme == "p") {
      ++bilabials;
      EXPECT_EQ(exporter::oculus_viseme_name(best), "PP") << s.phoneme << " at " << k;
      EXPECT_GT(w[1], 0.5f);
    }
  }
  EXPECT_EQ(bilabials, 3);
  const auto rest = exporter::oculus_visemes(t.frames.front());
  EXPECT_GT(rest[0], 0.5f);  // sil
  for (const Frame& f : t.frames) {
    float sum = 0;
    for (float w : exporter::oculus_visemes(f)) sum += w;
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
  }
  const auto lines = split(exporter::oculus_visemes_csv(t.frames, 100), '\n');
  EXPECT_EQ(lines[0], "time,sil,PP,FF,TH,DD,kk,CH,SS,nn,RR,aa,E,ih,oh,ou");
  EXPECT_EQ(lines.size(), t.frames.size() + 2);
}

TEST(Mapping, EveryBlendshapeMappedOrExplainedAndDocumented) {
  std::ifstream in(MIEN_EXPORT_DOC);
  ASSERT_TRUE(in) << MIEN_EXPORT_DOC;
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  for (const auto& m : exporter::kArkitMapping) {
    if (m.combine == exporter::Combine::unmapped) EXPECT_FALSE(m.note.empty()) << m.arkit << ": say why";
    else EXPECT_GT(m.term_count, 0) << m.arkit;
    // docs/export.md has a row "| name | AU | ... | mapped or unmapped ..." for it.
    const std::string row = "| " + std::string(m.arkit) + " | " + std::string(m.facs) + " |";
    const std::size_t at = text.find(row);
    ASSERT_NE(at, std::string::npos) << "docs/export.md has no row " << row;
    const std::string line = text.substr(at, text.find('\n', at) - at);
    EXPECT_EQ(line.find("unmapped") != std::string::npos, m.combine == exporter::Combine::unmapped) << line;
  }
  // Every muscle parameter appears in some blendshape.
  for (std::size_t p = 0; p < kMuscleParamCount; ++p) {
    bool used = false;
    for (const auto& m : exporter::kArkitMapping)
      for (std::size_t k = 0; k < m.term_count; ++k) used = used || index(m.terms[k].param) == p;
    EXPECT_TRUE(used) << kParamInfo[p].name;
  }
}

TEST(BuiltinMesh, EveryTargetMovesSomething) {
  const exporter::MorphMesh mesh = exporter::builtin_face_plate();
  EXPECT_GT(mesh.positions.size(), 100u);
  EXPECT_EQ(mesh.triangles.size() % 3, 0u);
  for (std::size_t i = 0; i < exporter::kBlendshapeCount; ++i) {
    ASSERT_EQ(mesh.targets[i].size(), mesh.positions.size());
    float moved = 0;
    for (const auto& d : mesh.targets[i]) moved = std::max({moved, std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
    EXPECT_GT(moved, 0.001f) << exporter::arkit_name(i);
  }
}

}  // namespace
}  // namespace mien
