// The hosted diagnostic (mien/diagnostic.hpp): the one
// FILE:LINE:COL: error: line, and Expected<T> over it.
#include "mien/diagnostic.hpp"

#include <gtest/gtest.h>

#include "mien/firmware/exit_codes.hpp"

namespace mien {
namespace {

Expected<int> parse_digit(const std::string& text) {
  if (text.size() != 1 || text[0] < '0' || text[0] > '9')
    return Diagnostic{{1, 1}, "expected one digit 0-9, not '" + text + "'"};
  return text[0] - '0';
}

Expected<int> digit_sum(const std::string& a, const std::string& b) {
  MIEN_TRY_ASSIGN(const int x, parse_digit(a));
  MIEN_TRY_ASSIGN(const int y, parse_digit(b));
  return x + y;
}

TEST(Diagnostic, FormatsFileLineColumnError) {
  EXPECT_EQ(format_diagnostic("s.xml", {{3, 14}, "unknown tag <SMILE>"}), "s.xml:3:14: error: unknown tag <SMILE>");
  // A place in another file (a TextGrid a script names) prints that file.
  EXPECT_EQ(format_diagnostic("s.xml", {{7, 2}, "bad label", "take.TextGrid"}), "take.TextGrid:7:2: error: bad label");
  const Diagnostic nowhere = Diagnostic::unplaced("espeak-ng failed");
  EXPECT_EQ(nowhere.at.line, 0);
  EXPECT_EQ(nowhere.at.column, 0);
  EXPECT_FALSE(nowhere.in_request);
}

TEST(Diagnostic, ExpectedCarriesTheValueOrTheDiagnostic) {
  EXPECT_EQ(digit_sum("3", "4").value(), 7);
  const Expected<int> bad = digit_sum("3", "x");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "expected one digit 0-9, not 'x'");
  const Expected<void> fine;
  EXPECT_TRUE(fine.ok());
  const Expected<void> failed = Diagnostic{{2, 5}, "no"};
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.error().at.column, 5);
}

TEST(Diagnostic, EveryProblemListResult) {
  const Result<int, Diagnostics> many = Diagnostics{{{1, 1}, "a"}, {{2, 1}, "b"}};
  ASSERT_FALSE(many.ok());
  EXPECT_EQ(many.error().size(), 2u);
}

TEST(ExitCodes, TheHouseRules) {
  EXPECT_EQ(firmware::kExitOk, 0);
  EXPECT_EQ(firmware::kExitFailure, 1);
  EXPECT_EQ(firmware::kExitBadInput, 2);
}

using DiagnosticDeathTest = ::testing::Test;

TEST_F(DiagnosticDeathTest, ReadingTheValueOfAFailedExpectedAborts) {
  GTEST_FLAG_SET(death_test_style, MIEN_DEATH_TEST_STYLE);
  EXPECT_DEATH((void)parse_digit("x").value(), "internal error: value\\(\\) of a failed Result \\(expected one digit");
}

}  // namespace
}  // namespace mien
