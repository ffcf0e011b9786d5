// The one error idiom (docs/errors.md): a function that produces a value or
// fails returns Result<T>, a value or the reason it failed; one that only
// succeeds or fails returns the bare error (Status, or Result<void, E>).
//
//   Result<Needs> measure_needs(const CuePlan& plan);
//
//   Result<Needs> needs = measure_needs(plan);
//   if (!needs) return needs.error();      // or: MIEN_TRY_ASSIGN(Needs n, measure_needs(plan));
//   use(needs.value());
//
//   MIEN_TRY(engine.configure(config));    // returns the Status from the enclosing function unless ok
//
// E is the engine's Status by default; hosted code uses the same template
// with its diagnostic (mien/diagnostic.hpp: Expected<T> =
// Result<T, Diagnostic>), and the cue decoder with its CueStatus.
//
// Freestanding (DESIGN.md "Engine rules"): no heap, no exceptions, no
// std::variant (its accessors throw), no <new>. The value and the error are
// both members, so T and E must be default-constructible (every value type
// in the tree is); on failure the value is a default T nobody can read.
// Reading value() of a failed Result, or error() of a successful one, is a
// broken invariant, never bad input: it ends in on_bad_result_access(E,
// what), found by argument-dependent lookup next to E (for Status: the
// engine's fatal hook mien_fatal).
#pragma once
#include <type_traits>
#include <utility>

#include "mien/engine/status.hpp"

namespace mien {

// Reading the wrong side of a Result with the engine's Status: fatal.
[[noreturn]] inline void on_bad_result_access(Status, const char* what) { mien_fatal(what); }

// Whether an error value means success (Status::ok, CueStatus::ok); an error
// type with no "ok" value (a diagnostic) never does.
template <class E>
constexpr bool error_is_success(const E& e) {
  if constexpr (std::is_enum_v<E>) {
    return e == E{};  // every error enum in the tree has ok = 0
  } else {
    (void)e;
    return false;
  }
}

template <class T, class E = Status>
class [[nodiscard]] Result {
  static_assert(std::is_default_constructible_v<T> && std::is_default_constructible_v<E>,
                "Result keeps both members (no <new>, no variant): T and E must be default-constructible");
  static_assert(!std::is_same_v<std::remove_cv_t<T>, E>, "a Result's value and error must be different types");

 public:
  // A value: success.
  constexpr Result(const T& value) : value_(value) {}        // NOLINT(google-explicit-constructor)
  constexpr Result(T&& value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  // An error: failure. An error value that means success (Status::ok) has no
  // value to go with it: a broken invariant.
  constexpr Result(const E& error) : error_(error), ok_(false) { refuse_success(); }  // NOLINT
  constexpr Result(E&& error) : error_(std::move(error)), ok_(false) { refuse_success(); }  // NOLINT

  constexpr bool ok() const { return ok_; }
  constexpr explicit operator bool() const { return ok_; }

  constexpr T& value() & { return check_value(), value_; }
  constexpr const T& value() const& { return check_value(), value_; }
  constexpr T&& value() && { return check_value(), std::move(value_); }
  constexpr T* operator->() { return &value(); }
  constexpr const T* operator->() const { return &value(); }
  constexpr T& operator*() & { return value(); }
  constexpr const T& operator*() const& { return value(); }
  constexpr T&& operator*() && { return std::move(*this).value(); }

  constexpr const E& error() const& { return check_error(), error_; }
  constexpr E&& error() && { return check_error(), std::move(error_); }

 private:
  constexpr void refuse_success() const {
    if (error_is_success(error_)) on_bad_result_access(error_, "Result made from an error that means success");
  }
  constexpr void check_value() const {
    if (!ok_) on_bad_result_access(error_, "value() of a failed Result");
  }
  constexpr void check_error() const {
    if (ok_) on_bad_result_access(error_, "error() of a successful Result");
  }

  T value_{};
  E error_{};
  bool ok_ = true;
};

// Success or an error, nothing else (hosted: Expected<void>). With an error
// enum the enum itself says as much; this is for error types without an ok.
template <class E>
class [[nodiscard]] Result<void, E> {
  static_assert(std::is_default_constructible_v<E>, "E must be default-constructible");

 public:
  constexpr Result() = default;                                            // success
  constexpr Result(const E& error) : error_(error), ok_(error_is_success(error_)) {}  // NOLINT
  constexpr Result(E&& error) : error_(std::move(error)), ok_(error_is_success(error_)) {}  // NOLINT

  constexpr bool ok() const { return ok_; }
  constexpr explicit operator bool() const { return ok_; }

  constexpr const E& error() const& { return check_error(), error_; }
  constexpr E&& error() && { return check_error(), std::move(error_); }

 private:
  constexpr void check_error() const {
    if (ok_) on_bad_result_access(error_, "error() of a successful Result");
  }

  E error_{};
  bool ok_ = true;
};

template <class T, class E>
constexpr bool ok(const Result<T, E>& r) {
  return r.ok();
}

namespace detail {
// Whether MIEN_TRY's expression succeeded: ok(x) by argument-dependent
// lookup (mien::ok for Status and Result, cue::ok for CueStatus), called
// from here so a member named ok() at the macro's use site cannot hide it.
template <class X>
constexpr bool try_ok(const X& x) {
  return ok(x);
}
// What MIEN_TRY returns on failure: a bare error code as it is, a Result's error.
template <class E>
constexpr E try_error(E e) {
  return e;
}
template <class T, class E>
constexpr E try_error(Result<T, E>&& r) {
  return std::move(r).error();
}
}  // namespace detail

}  // namespace mien

// The propagation helpers. They take a Status, any error enum with an ok() beside it (CueStatus)
// and any Result; the enclosing function returns that error type or a Result
// with it.
//
// MIEN_TRY(expr): evaluates expr once; unless it is ok, returns its error.
#define MIEN_TRY(expr)                                                          \
  do {                                                                          \
    if (auto mien_try_result_ = (expr); !::mien::detail::try_ok(mien_try_result_))  \
      return ::mien::detail::try_error(std::move(mien_try_result_));           \
  } while (false)

// MIEN_TRY_ASSIGN(lhs, expr): expr is a Result; unless it is ok, returns its
// error; else assigns its value to lhs (which may declare: `auto needs`).
#define MIEN_TRY_ASSIGN(lhs, expr) MIEN_TRY_ASSIGN_IMPL_(MIEN_TRY_CONCAT_(mien_try_, __LINE__), lhs, expr)
#define MIEN_TRY_CONCAT_(a, b) MIEN_TRY_CONCAT_IMPL_(a, b)
#define MIEN_TRY_CONCAT_IMPL_(a, b) a##b
#define MIEN_TRY_ASSIGN_IMPL_(tmp, lhs, expr)                                   \
  auto tmp = (expr);                                                            \
  if (!::mien::detail::try_ok(tmp)) return ::mien::detail::try_error(std::move(tmp));              \
  lhs = std::move(tmp).value()
