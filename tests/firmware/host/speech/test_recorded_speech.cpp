// Recorded speech through the whole front-end and the engine: TextGrids as
// Montreal Forced Aligner writes them (IPA phone sets, UTF-8 and UTF-16) and
// Rhubarb Lip Sync's mouth cues (JSON and TSV) give the lip shapes the same
// checks as synthesised speech in tests/lipsync, at every segment's centre:
//   bilabials:     orbicularis_oris_pressor >= 0.5 and masseter <= 0.15
//   labiodentals:  orbicularis_oris_funneler >= 0.3
//   rounded vowels orbicularis_oris_funneler >= 0.4
// The fixtures are normal speech (no emotion, no pause edge at a closure),
// so the checks hold for any lip model that closes bilabials.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <string>

#include "../support/play_markup.hpp"
#include "engine_harness.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"

namespace mien {
namespace {

const std::string kData = MIEN_SPEECH_TEST_DATA;

using testing::Take;
// Parses the markup as if it were a file in the fixtures' folder and plays it.
Take play(const std::string& markup) { return testing::play_markup(kData + "/recorded.xml", markup); }

double at(const Take& r, double t, Param p) {
  const auto k = static_cast<std::size_t>(std::lround(t * r.script.config.tick_hz));
  return k < r.frames.size() ? r.frames[k].value[index(p)] / 16384.0 : -1;
}

// Checks every segment of utterance 0 whose IPA is in one of the classes.
struct Counts {
  int bilabial = 0, labiodental = 0, rounded = 0;
};
Counts check_lips(const Take& r) {
  const std::set<std::string> bilabial = {"m", "b", "p", "pʰ", "m̩"}, labiodental = {"f", "v"},
                              rounded = {"uː", "u", "ʉː", "ow", "oʊ"};
  Counts n;
  for (const auto& s : r.speech.utterances.at(0).segments) {
    const double centre = (s.start_s + s.end_s) / 2;
    if (bilabial.count(s.ipa)) {
      ++n.bilabial;
      EXPECT_GE(at(r, centre, Param::orbicularis_oris_pressor), 0.5) << s.ipa << " at " << centre;
      EXPECT_LE(at(r, centre, Param::masseter), 0.15) << s.ipa << " at " << centre;
    } else if (labiodental.count(s.ipa)) {
      ++n.labiodental;
      EXPECT_GE(at(r, centre, Param::orbicularis_oris_funneler), 0.3) << s.ipa << " at " << centre;
    } else if (rounded.count(s.ipa)) {
      ++n.rounded;
      const double t = s.second_half ? s.start_s + 0.75 * (s.end_s - s.start_s) : centre;
      EXPECT_GE(at(r, t, Param::orbicularis_oris_funneler), 0.4) << s.ipa << " at " << t;
    }
  }
  return n;
}

TEST(RecordedSpeech, MfaIpaTextGridClosesBilabialsAndRoundsVowels) {
  const Take r = play("<PHONEME time=\"0.5\" textgrid=\"mfa3_english_ipa.TextGrid\"/>");
  const Counts n = check_lips(r);
  EXPECT_EQ(n.bilabial, 5);  // m b | b b | m
  EXPECT_EQ(n.labiodental, 4);
  EXPECT_EQ(n.rounded, 1);
}

TEST(RecordedSpeech, SegmentsAreTimedToTheTick) {
  const Take r = play("<PHONEME time=\"0.5\" textgrid=\"mfa3_english_ipa.TextGrid\"/>");
  const auto& segs = r.speech.utterances.at(0).segments;
  // The TextGrid's own times, moved by time="0.5": m of "maybe" 0.30-0.39 s.
  ASSERT_GE(segs.size(), 3u);
  EXPECT_EQ(segs[1].ipa, "m");
  EXPECT_NEAR(segs[1].start_s, 0.8, 1e-9);
  EXPECT_NEAR(segs[1].end_s, 0.89, 1e-9);
  // The lip channel gets them in Q8 ticks at 100 Hz, rounded to 1/256 tick.
  bool found = false;
  for (const LipSegment& s : r.script.segments) {
    if (s.viseme == Viseme::PP && s.start == std::lround(0.80 * 100 * 256)) {
      found = true;
      EXPECT_EQ(s.end, std::lround(0.89 * 100 * 256));
    }
  }
  EXPECT_TRUE(found);
  // The last phone ends where the TextGrid does (3.0 s + 0.5 s).
  EXPECT_NEAR(segs.back().end_s, 3.5, 1e-9);
}

TEST(RecordedSpeech, Utf16TextGridGivesTheSameFramesAsUtf8) {
  const Take a = play("<PHONEME time=\"0\" textgrid=\"mfa_ipa_labels.TextGrid\"/>");
  const Take b = play("<PHONEME time=\"0\" textgrid=\"mfa_ipa_labels_utf16.TextGrid\" tier=\"phones\"/>");
  ASSERT_EQ(a.frames.size(), b.frames.size());
  ASSERT_GT(a.frames.size(), 600u);
  for (std::size_t k = 0; k < a.frames.size(); ++k) ASSERT_EQ(a.frames[k].value, b.frames[k].value) << k;
  // m̩ (syllabic m) is a bilabial like m.
  check_lips(a);
}

// Rhubarb: "bob, me, wow" as cue files (X rest, A closed, D wide open, C
// open, B teeth, F puckered).
void check_rhubarb(const Take& r) {
  const auto& segs = r.speech.utterances.at(0).segments;
  int closed = 0, open = 0;
  for (const auto& s : segs) {
    const double c = (s.start_s + s.end_s) / 2;
    if (s.phoneme == "A") {
      ++closed;
      EXPECT_GE(at(r, c, Param::orbicularis_oris_pressor), 0.5) << "A at " << c;
      EXPECT_LE(at(r, c, Param::masseter), 0.15) << "A at " << c;
    } else if (s.phoneme == "D") {
      ++open;
      EXPECT_GE(at(r, c, Param::masseter), 0.3) << "D at " << c;
    } else if (s.phoneme == "C") {
      EXPECT_GE(at(r, c, Param::masseter), 0.2) << "C at " << c;
    } else if (s.phoneme == "F") {
      EXPECT_GE(at(r, c, Param::orbicularis_oris_funneler), 0.4) << "F at " << c;
    }
  }
  EXPECT_EQ(closed, 3);
  EXPECT_EQ(open, 2);
}

TEST(RecordedSpeech, RhubarbJsonOpensOnOpenShapesAndClosesOnA) {
  check_rhubarb(play("<PHONEME time=\"0\" rhubarb=\"bob_me_wow.json\"/>"));
}

TEST(RecordedSpeech, RhubarbTsvGivesTheSameFramesAsJson) {
  const Take a = play("<PHONEME time=\"0.25\" rhubarb=\"bob_me_wow.json\"/>");
  const Take b = play("<PHONEME time=\"0.25\" rhubarb=\"bob_me_wow.tsv\"/>");
  check_rhubarb(b);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) ASSERT_EQ(a.frames[k].value, b.frames[k].value) << k;
}

TEST(RecordedSpeech, FileErrorsNameTheFileLineAndColumn) {
  compose::SpeechResult speech;
  auto parsed = script::parse_script(kData + "/recorded.xml",
                                       "<PHONEME time=\"0\" textgrid=\"mfa3_english_ipa.TextGrid\" tier=\"syllables\"/>");
  ASSERT_TRUE(parsed.errors.empty());
  auto errors = compose::resolve_speech(parsed.script, {}, speech);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].file, "");  // the tier= attribute is what to change
  EXPECT_EQ(errors[0].at.column, 62);  // the value of tier=
  EXPECT_NE(errors[0].message.find("no tier named \"syllables\""), std::string::npos) << errors[0].message;
  EXPECT_NE(errors[0].message.find("\"utterances\", \"words\", \"phones\""), std::string::npos) << errors[0].message;
}

}  // namespace
}  // namespace mien
