// The front-end's translation of markup to a plan in ticks.
#include <gtest/gtest.h>

#include "mien/compose/rehearsal.hpp"
#include "mien/script/script.hpp"

namespace mien::script {

using compose::dry_run;
using script::parse_script;
namespace {

TEST(Markup, ParsesConfigAndMovementsToTicks) {
  const auto r = parse_script("t.xml",
                              "<CONFIG tick_hz=\"50\" seed=\"42\" threshold=\"0.02\" dmin_onset=\"0.2\" "
                              "dmin_offset=\"0.4\" dmin_offset.masseter=\"0.1\" priority=\"emotion,speech\"/>\n"
                              "<MOVEMENT channel=\"emotion\" time=\"1\" duration=\"2\" onset=\"0.5\" offset=\"0.25\" "
                              "zygomatic_major=\"0.5\"/>\n");
  ASSERT_TRUE(r.errors.empty()) << r.errors[0].message;
  const Script& s = r.script;
  EXPECT_EQ(s.config.tick_hz, 50);
  EXPECT_EQ(s.config.seed, 42u);
  EXPECT_EQ(s.config.threshold, 328);
  EXPECT_EQ(s.config.dmin_onset[0], 10);
  EXPECT_EQ(s.config.dmin_offset[0], 20);
  EXPECT_EQ(s.config.dmin_offset[index(Param::masseter)], 5);
  EXPECT_EQ(s.config.priority[0], Channel::emotion);
  EXPECT_EQ(s.config.priority[1], Channel::speech);
  EXPECT_EQ(s.config.priority[2], Channel::manipulator);  // the rest in default order
  ASSERT_EQ(s.movements.size(), 1u);
  const MovementSpec& m = s.movements[0].spec;
  EXPECT_EQ(m.start, 50);
  EXPECT_EQ(m.end, 150);
  EXPECT_EQ(m.onset, 25);
  EXPECT_EQ(m.offset, 13);  // 12.5 rounds half away from zero
  EXPECT_EQ(m.target[index(Param::zygomatic_major_l)], 8192);
  EXPECT_EQ(m.target[index(Param::zygomatic_major_r)], 8192);
  EXPECT_EQ(s.last_tick, 150);
  EXPECT_EQ(s.movements[0].at.line, 2);
}

TEST(Markup, SortsMovementsByStartAndDefaultsOnsetOffset) {
  const auto r = parse_script("t.xml",
                              "<MOVEMENT channel=\"head\" time=\"2\" duration=\"3\" head_yaw=\"-0.4\"/>"
                              "<MOVEMENT channel=\"emotion\" time=\"0\" duration=\"0.3\" masseter=\"0.4\"/>");
  ASSERT_TRUE(r.errors.empty());
  ASSERT_EQ(r.script.movements.size(), 2u);
  EXPECT_EQ(r.script.movements[0].spec.channel, Channel::emotion);
  EXPECT_EQ(r.script.movements[0].spec.onset, 10);  // a third of 0.3 s
  EXPECT_EQ(r.script.movements[1].spec.onset, 30);  // 0.3 s
  EXPECT_EQ(r.script.movements[1].spec.target[index(Param::head_yaw)], -6554);
}

TEST(Markup, ThePapersTypographicQuotesWork) {
  const auto r = parse_script("t.xml",
                              "<MOVEMENT channel=\xE2\x80\x9C" "emotion\xE2\x80\x9D time=\xE2\x80\x9C" "0\xE2\x80\x9D "
                              "duration=\xE2\x80\x9C" "2.0\xE2\x80\x9D masseter=\xE2\x80\x9C" "0.7\xE2\x80\x9D />\n"
                              "<MOVEMENT channel=\"emotion\" time=\"x\" duration=\"1\"/>");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].at.line, 2);
  EXPECT_EQ(r.errors[0].at.column, 29);
}

TEST(Markup, ColumnsCountCharactersNotBytes) {
  const auto r = parse_script("t.xml", "<!-- \xC3\xA9\xC3\xA9 --><BAD/>");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].at.column, 12);  // "<!-- éé -->" is 11 characters, 13 bytes
}

TEST(Markup, DryRunFindsCapacityProblemsWithTheirLine) {
  std::string text;
  for (int i = 0; i < 7; ++i)
    text += "<MOVEMENT channel=\"gaze\" time=\"" + std::to_string(0.01 * (i + 1)) + "\" duration=\"" +
            std::to_string(3 + 0.01 * i) + "\" eye_yaw=\"0.1\"/>\n";
  const auto r = parse_script("t.xml", text);
  ASSERT_TRUE(r.errors.empty());
  const auto errors = dry_run(r.script);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].at.line, 6);
  EXPECT_NE(errors[0].message.find("too many gaze movements"), std::string::npos);
}

}  // namespace
}  // namespace mien::script

namespace mien::script {
namespace {

// One rule for time=, duration=, onset=, offset=: a whole number of 100 or
// more without a point may be milliseconds; up to an hour it is read as
// seconds with a warning, beyond it is refused.
TEST(Markup, MillisecondLookingTimesWarnUpToAnHourAndAreRefusedBeyond) {
  const auto ok = parse_script("t.xml", R"(<MOVEMENT channel="emotion" time="0" duration="600" zygomatic_major="0.5"/>)");
  ASSERT_TRUE(ok.errors.empty());
  ASSERT_EQ(ok.script.warnings.size(), 1u);
  EXPECT_NE(ok.script.warnings[0].find("t.xml:1:38: warning: duration=\"600\" is 600 s (10 min)"), std::string::npos)
      << ok.script.warnings[0];
  EXPECT_NE(ok.script.warnings[0].find("duration=\"0.6\""), std::string::npos);
  const auto late = parse_script("t.xml", R"(<MOVEMENT channel="emotion" time="999999" duration="1" zygomatic_major="0.5"/>)");
  ASSERT_EQ(late.errors.size(), 1u);
  EXPECT_EQ(late.errors[0].at.column, 29);
  EXPECT_NE(late.errors[0].message.find("did you mean time=\"999.999\""), std::string::npos) << late.errors[0].message;
  const auto point = parse_script("t.xml", R"(<MOVEMENT channel="emotion" time="999999.0" duration="1" zygomatic_major="0.5"/>)");
  EXPECT_TRUE(point.errors.empty());
  EXPECT_TRUE(point.script.warnings.empty());
}

}  // namespace
}  // namespace mien::script
