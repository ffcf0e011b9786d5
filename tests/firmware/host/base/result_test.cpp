// The one error idiom (docs/errors.md): Result<T, E> holds a value or an
// error, MIEN_TRY / MIEN_TRY_ASSIGN propagate the error, and reading the
// wrong side is a broken invariant (the fatal hook), never a silent default.
#include "mien/engine/result.hpp"

#include <gtest/gtest.h>

#include "mien/cue/format.hpp"

namespace mien {
namespace {

Result<int> half(int x) {
  if (x % 2 != 0) return Status::invalid_config;
  return x / 2;
}

// MIEN_TRY_ASSIGN: the value on success, the callee's error otherwise.
Result<int> quarter(int x) {
  MIEN_TRY_ASSIGN(const int h, half(x));
  MIEN_TRY_ASSIGN(const int q, half(h));
  return q;
}

int calls = 0;
Status counted(Status s) {
  ++calls;
  return s;
}

// MIEN_TRY on a bare Status: the first failure is returned, later calls are not made.
Status two_steps(Status first, Status second) {
  MIEN_TRY(counted(first));
  MIEN_TRY(counted(second));
  return Status::ok;
}

// MIEN_TRY on a Result whose value is not needed, inside a Status function.
Status check_quarter(int x) {
  MIEN_TRY(quarter(x));
  return Status::ok;
}

// MIEN_TRY on the cue decoder's own error enum (cue::ok by argument-dependent lookup).
cue::CueStatus cue_steps(cue::CueStatus first) {
  MIEN_TRY(first);
  return cue::CueStatus::bad_config;
}

TEST(Result, HoldsTheValueOrTheError) {
  const Result<int> good = half(8);
  ASSERT_TRUE(good.ok());
  EXPECT_TRUE(static_cast<bool>(good));
  EXPECT_TRUE(ok(good));
  EXPECT_EQ(good.value(), 4);
  EXPECT_EQ(*good, 4);

  const Result<int> bad = half(3);
  ASSERT_FALSE(bad.ok());
  EXPECT_FALSE(static_cast<bool>(bad));
  EXPECT_EQ(bad.error(), Status::invalid_config);
}

TEST(Result, TryAssignPropagatesTheFirstError) {
  EXPECT_EQ(quarter(12).value(), 3);
  EXPECT_EQ(quarter(6).error(), Status::invalid_config);  // 6 / 2 = 3 is odd: the second half fails
  EXPECT_EQ(quarter(5).error(), Status::invalid_config);
}

TEST(Result, TryReturnsTheFirstFailureAndStops) {
  calls = 0;
  EXPECT_EQ(two_steps(Status::ok, Status::ok), Status::ok);
  EXPECT_EQ(calls, 2);
  calls = 0;
  EXPECT_EQ(two_steps(Status::capacity_exceeded, Status::ok), Status::capacity_exceeded);
  EXPECT_EQ(calls, 1);
  calls = 0;
  EXPECT_EQ(two_steps(Status::ok, Status::late_movement), Status::late_movement);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(check_quarter(8), Status::ok);
  EXPECT_EQ(check_quarter(7), Status::invalid_config);
}

TEST(Result, TryTakesOtherErrorEnums) {
  EXPECT_EQ(cue_steps(cue::CueStatus::truncated), cue::CueStatus::truncated);
  EXPECT_EQ(cue_steps(cue::CueStatus::ok), cue::CueStatus::bad_config);
}

TEST(Result, VoidResultOfAnEnumIsOkExactlyForOk) {
  const Result<void, Status> fine = Status::ok;
  EXPECT_TRUE(fine.ok());
  const Result<void, Status> full = Status::ring_full;
  ASSERT_FALSE(full.ok());
  EXPECT_EQ(full.error(), Status::ring_full);
  EXPECT_TRUE(Result<void>().ok());
}

TEST(Result, MovesItsValueOut) {
  struct Big {
    int data[64] = {};
  };
  Result<Big> r = Big{{7}};
  const Big b = std::move(r).value();
  EXPECT_EQ(b.data[0], 7);
}

using ResultDeathTest = ::testing::Test;

TEST_F(ResultDeathTest, ReadingTheWrongSideIsFatal) {
  GTEST_FLAG_SET(death_test_style, MIEN_DEATH_TEST_STYLE);
  EXPECT_DEATH((void)half(3).value(), "mien_fatal: value\\(\\) of a failed Result");
  EXPECT_DEATH((void)half(4).error(), "mien_fatal: error\\(\\) of a successful Result");
  // Status::ok carries no value: a Result<T> cannot be made from it.
  EXPECT_DEATH((void)Result<int>(Status::ok), "mien_fatal: Result made from an error that means success");
}

}  // namespace
}  // namespace mien
