#pragma once
/// @file
/// Status and Result<T>: expected failures are values the caller handles (STYLE.md, habit 5).

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace airhunt {

/// What went wrong, coarse enough for a caller to branch on.
enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  ///< bad input: a malformed file, an unknown key, a value out of range
  kNotFound,         ///< a file, key or object that does not exist
  kParseError,       ///< text that does not follow its format (file name and line in the message)
  kInfeasible,       ///< the problem has no solution (e.g. cyclic precedence)
  kTimeout,          ///< a time or iteration budget ran out before any answer
  kUnavailable,      ///< a service (VLM server) could not be reached
  kIoError,          ///< the operating system refused a read or write
  kInternal,         ///< a bug: an invariant that should have held did not
};

/// Stable lower-case name of a code, e.g. "invalid_argument".
[[nodiscard]] const char* StatusCodeName(StatusCode code);

/// A status code plus a message for people. Cheap to copy when ok.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }

  [[nodiscard]] bool ok() const { return code_ == StatusCode::kOk; }
  [[nodiscard]] StatusCode code() const { return code_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  /// "invalid_argument: sop file 'x.sop' line 7: expected an integer, got 'abc'".
  [[nodiscard]] std::string ToString() const;

  /// Returns a copy whose message is prefixed by `context + ": "` (for adding a file name).
  [[nodiscard]] Status WithContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status ParseError(std::string m) { return {StatusCode::kParseError, std::move(m)}; }
inline Status Infeasible(std::string m) { return {StatusCode::kInfeasible, std::move(m)}; }
inline Status Timeout(std::string m) { return {StatusCode::kTimeout, std::move(m)}; }
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

/// Thrown by value() on a Result that holds an error: calling it without checking is API misuse.
class BadResultAccess : public std::logic_error {
 public:
  explicit BadResultAccess(const Status& s) : std::logic_error("Result holds an error: " + s.ToString()) {}
};

/// Either a value or a non-ok Status (in the spirit of absl::StatusOr).
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Status status) : data_(std::move(status)) {  // NOLINT: implicit by design
    if (std::get<Status>(data_).ok()) {
      data_ = Internal("Result constructed from an ok Status without a value");
    }
  }

  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(data_); }
  [[nodiscard]] Status status() const { return ok() ? Status::Ok() : std::get<Status>(data_); }

  [[nodiscard]] T& value() & {
    if (!ok()) throw BadResultAccess(std::get<Status>(data_));
    return std::get<T>(data_);
  }
  [[nodiscard]] const T& value() const& {
    if (!ok()) throw BadResultAccess(std::get<Status>(data_));
    return std::get<T>(data_);
  }
  [[nodiscard]] T&& value() && {
    if (!ok()) throw BadResultAccess(std::get<Status>(data_));
    return std::get<T>(std::move(data_));
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace airhunt

/// Returns the status from the enclosing function when `expr` is not ok.
#define AIRHUNT_RETURN_IF_ERROR(expr)              \
  do {                                             \
    ::airhunt::Status airhunt_status_ = (expr);    \
    if (!airhunt_status_.ok()) return airhunt_status_; \
  } while (false)

/// Always-on invariant check (STYLE.md habit 5): aborts with file and line when it fails.
#define AIRHUNT_CHECK(cond)                                                          \
  do {                                                                               \
    if (!(cond)) ::airhunt::internal::CheckFailed(#cond, __FILE__, __LINE__);        \
  } while (false)

namespace airhunt::internal {
[[noreturn]] void CheckFailed(const char* condition, const char* file, int line);
}  // namespace airhunt::internal
