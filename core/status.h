// Status and StatusOr<T>: the error values every parser, loader and I/O path returns.
//
// A Status is either OK or a code with a message a user can act on: it names the file, the
// field and what was expected ("deploy/configs/reacher.yaml:12: field 'ppo.n_steps': expected
// a positive integer, got 'abc'"). Library code never exits the process; it returns a Status
// that the caller must look at ([[nodiscard]]). Both types are plain values: copyable, no
// shared state, safe to pass between threads.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace clrvis {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // the input is malformed: wrong field, wrong type, out of range
  kNotFound,            // a file, topic or id that does not exist
  kFailedPrecondition,  // the call is valid but not in this state (e.g. not reset)
  kIoError,             // the operating system refused a read, write or open
  kInternal,            // a library we call reported an error (MuJoCo, OSMesa, Fast DDS)
  kUnavailable,         // a peer or resource is not there yet; retrying may help
  kDeadlineExceeded,    // a wait ran out of time
  kCancelled,           // a stop was requested
  kAlreadyExists,       // a repeated message or record: recognised and not applied twice
  kDataLoss,            // stored data is damaged: going on would lose what it holds
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "InvalidArgument: <message>", or "OK".
  std::string ToString() const;

  // Returns a status with `context` put in front of the message ("loading x.yaml: ...").
  Status WithContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status FailedPrecondition(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status DeadlineExceeded(std::string m) {
  return {StatusCode::kDeadlineExceeded, std::move(m)};
}
inline Status Cancelled(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }
inline Status AlreadyExists(std::string m) { return {StatusCode::kAlreadyExists, std::move(m)}; }
inline Status DataLoss(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }

// A value or the Status saying why there is none.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT: implicit by design
    assert(!status_.ok() && "StatusOr built from an OK status has no value");
    if (status_.ok()) status_ = Internal("StatusOr built from an OK status");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }

  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() & { return *value_; }
  const T& operator*() const& { return *value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace clrvis

// Returns from the enclosing function if `expr` is not OK.
#define CLRVIS_RETURN_IF_ERROR(expr)                 \
  do {                                               \
    ::clrvis::Status clrvis_status_ = (expr);        \
    if (!clrvis_status_.ok()) return clrvis_status_; \
  } while (0)

#define CLRVIS_CONCAT_INNER_(a, b) a##b
#define CLRVIS_CONCAT_(a, b) CLRVIS_CONCAT_INNER_(a, b)
#define CLRVIS_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                  \
  if (!tmp.ok()) return tmp.status();                 \
  lhs = std::move(tmp).value()

// `CLRVIS_ASSIGN_OR_RETURN(auto x, MakeX());` declares x or returns MakeX()'s error.
#define CLRVIS_ASSIGN_OR_RETURN(lhs, expr) \
  CLRVIS_ASSIGN_OR_RETURN_IMPL_(CLRVIS_CONCAT_(clrvis_statusor_, __LINE__), lhs, expr)
