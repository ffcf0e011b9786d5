// The live session's wire format (firmware/host/live/protocol.hpp) and line
// splitting (line_reader.hpp): what is refused, at which column, and what
// is only warned about.
#include <gtest/gtest.h>

#include <string>

#include "mien/live/line_reader.hpp"
#include "mien/live/protocol.hpp"

namespace mien::live {
namespace {

std::string error_of(const std::string& line) {
  auto r = parse_request(line, 7);
  return r.ok() ? std::string("(accepted)") : r.error().text();
}

TEST(Protocol, AcceptsARequestWithItsId) {
  auto r = parse_request(R"({"type":"say","id":"a","text":"Hi."})", 1);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().kind, Kind::say);
  EXPECT_EQ(r.value().id, "a");
  EXPECT_TRUE(r.value().warnings.empty());
}

TEST(Protocol, RefusesWithTheCliWordingAndColumn) {
  EXPECT_EQ(error_of(R"({"type":"say","text":5})"), "request 7: line 1:22: error: 'text' must be a string");
  EXPECT_EQ(error_of(R"({"type":"sya"})"), "request 7: line 1:9: error: unknown request type 'sya' (did you mean 'say'?)");
  EXPECT_EQ(error_of(R"([1])"), "request 7: line 1:1: error: a request is a JSON object: {\"type\": ..., ...}");
  EXPECT_EQ(error_of(R"({"text":"x"})"), "request 7: line 1:1: error: a request needs a \"type\"");
  EXPECT_EQ(error_of(R"({"type":"state","id":1.5})"), "request 7: line 1:22: error: 'id' must be a string or a whole number");
}

TEST(Protocol, NotJsonAtTheCharacterWhereItStops) {
  const std::string e = error_of("{\"type\":\"é\",}");  // the é is one character, two bytes
  EXPECT_EQ(e.rfind("request 7: line 1:13: error: not JSON", 0), 0u) << e;
}

TEST(Protocol, RefusesInvalidUtf8AndOverlongRequests) {
  EXPECT_EQ(error_of("{\"type\":\"say\",\"text\":\"\xC0\xAF\"}"), "request 7: line 1:23: error: invalid UTF-8 (byte 23)");
  EXPECT_EQ(error_of("{\"type\":\"say\",\"text\":\"\xED\xA0\x80\"}"), "request 7: line 1:23: error: invalid UTF-8 (byte 23)");
  const std::string big(kMaxRequestBytes + 1, ' ');
  EXPECT_NE(error_of(big).find("more than the limit of 1048576"), std::string::npos);
}

TEST(Protocol, UnknownFieldsAreWarningsWithASuggestion) {
  auto r = parse_request(R"({"type":"say","txet":"x","text":"Hi."})", 3);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.value().warnings.size(), 1u);
  EXPECT_EQ(r.value().warnings[0],
            "request 3: line 1:22: warning: unknown field 'txet' of a say request, ignored (did you mean 'text'?)");
}

TEST(Protocol, ColumnsAreTheValuesNotTheKeysTextInAString) {
  EXPECT_EQ(column_of_field(R"({"type":"say","text":"say \"rate\": fast","rate":5})", "rate"), 50);
  EXPECT_EQ(column_of_field(R"({"type": "say", "text": "é", "rate": 5})", "rate"), 38);  // characters, not bytes
  EXPECT_EQ(column_of_field("not json \"rate\": 5", "rate"), 18);                     // by its text
}

TEST(Protocol, MarksAndAudioStartedFieldsAreChecked) {
  EXPECT_EQ(error_of(R"({"type":"marks","id":"m","marks":[],"format":1})"),
            "request 7: line 1:46: error: 'format' must be a string");
  EXPECT_EQ(error_of(R"({"type":"audio_started","marks":"m","time":"now"})"),
            "request 7: line 1:44: error: 'time' must be a number");
  EXPECT_EQ(error_of(R"({"type":"audio_started","marks":1.5,"time":1})"),
            "request 7: line 1:33: error: 'marks' must be a string or a whole number");
}

TEST(LineReader, SplitsLinesAndDropsAnOverlongOneToItsNewline) {
  LineReader reader(8);
  const std::string input = "ab\r\n0123456789012\nc\nlast";
  reader.feed(input.data(), input.size());
  reader.finish();
  LineReader::Line l;
  ASSERT_TRUE(reader.next(l));
  EXPECT_EQ(l.text, "ab");
  ASSERT_TRUE(reader.next(l));
  EXPECT_FALSE(l.error.empty());
  ASSERT_TRUE(reader.next(l));
  EXPECT_EQ(l.text, "c");
  ASSERT_TRUE(reader.next(l));
  EXPECT_EQ(l.text, "last");
  EXPECT_FALSE(reader.next(l));
  EXPECT_EQ(reader.buffered(), 0u);
}

TEST(LineReader, NeverBuffersMoreThanItsLimit) {
  LineReader reader(16);
  const std::string chunk(1000, 'x');
  for (int i = 0; i < 100; ++i) reader.feed(chunk.data(), chunk.size());
  EXPECT_LE(reader.buffered(), 16u);
  LineReader::Line l;
  ASSERT_TRUE(reader.next(l));  // one error for the whole line
  EXPECT_FALSE(l.error.empty());
  EXPECT_FALSE(reader.next(l));
}

}  // namespace
}  // namespace mien::live
