#pragma once
// One exception root for the whole product, with thin leaves. Every error carries a stable,
// machine-readable UPPER_SNAKE reason (e.g. "PRESSURE_OUT_OF_RANGE") and a human message.
// Each leaf maps to one canonical status code (describe_error below); the gRPC layer only
// translates that code, so every transport and the operation log agree.
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <string>

namespace spg {

class Error : public std::runtime_error {
 public:
  Error(std::string reason, const std::string& message)
      : std::runtime_error(message), reason_(std::move(reason)) {}
  /// Stable machine-readable reason, UPPER_SNAKE.
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string reason_;
};

/// Malformed or non-physical input (NaN, negative pressure, empty table, bad file). ->
/// INVALID_ARGUMENT
class InvalidArgument : public Error {
 public:
  using Error::Error;
};
/// A query or target outside what the model or profile covers; the message names the range.
/// -> OUT_OF_RANGE
class OutOfRange : public Error {
 public:
  OutOfRange(std::string reason, const std::string& message, double lo, double hi)
      : Error(std::move(reason), message), lo_(lo), hi_(hi) {}
  double lo() const noexcept { return lo_; }
  double hi() const noexcept { return hi_; }

 private:
  double lo_;
  double hi_;
};
/// A referenced item does not exist. -> NOT_FOUND
class NotFound : public Error {
 public:
  using Error::Error;
};
/// The system is not in a state that allows the operation (no model, no profile). ->
/// FAILED_PRECONDITION
class FailedPrecondition : public Error {
 public:
  using Error::Error;
};
/// Another operation holds the resource. -> ABORTED
class Aborted : public Error {
 public:
  using Error::Error;
};
/// Hardware went away or does not answer. -> UNAVAILABLE
class Unavailable : public Error {
 public:
  using Error::Error;
};
/// The operation was cancelled by its caller or its deadline. -> CANCELLED / DEADLINE_EXCEEDED
class Cancelled : public Error {
 public:
  using Error::Error;
};

/// The caller has no valid identity (no or a wrong token or certificate). -> UNAUTHENTICATED
class Unauthenticated : public Error {
 public:
  using Error::Error;
};
/// The caller's role does not allow the call; the message names the role needed.
/// -> PERMISSION_DENIED
class PermissionDenied : public Error {
 public:
  using Error::Error;
};

/// Mixin naming the request field at fault; thrown through the leaves below.
class FieldTag {
 public:
  explicit FieldTag(std::string field) : field_(std::move(field)) {}
  virtual ~FieldTag() = default;
  FieldTag(const FieldTag&) = default;
  FieldTag& operator=(const FieldTag&) = default;
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

/// INVALID_ARGUMENT for one request field.
class InvalidField : public InvalidArgument, public FieldTag {
 public:
  InvalidField(std::string field, std::string reason, const std::string& message)
      : InvalidArgument(std::move(reason), message), FieldTag(std::move(field)) {}
};

/// OUT_OF_RANGE for one request field, with the accepted range.
class FieldOutOfRange : public OutOfRange, public FieldTag {
 public:
  FieldOutOfRange(std::string field, std::string reason, const std::string& message, double lo,
                  double hi)
      : OutOfRange(std::move(reason), message, lo, hi), FieldTag(std::move(field)) {}
};

/// ABORTED because another motion holds the gripper; names the running one.
class MotionInProgress : public Aborted {
 public:
  MotionInProgress(std::string operation, std::string operation_id)
      : Aborted("MOTION_IN_PROGRESS",
                "another motion is running: " + operation + " (" + operation_id + ")"),
        operation_(std::move(operation)),
        operation_id_(std::move(operation_id)) {}
  const std::string& operation() const noexcept { return operation_; }
  const std::string& operation_id() const noexcept { return operation_id_; }

 private:
  std::string operation_;
  std::string operation_id_;
};

/// Canonical codes, numbered as google.rpc.Code (and gRPC's status codes).
enum class Code {
  kOk = 0,
  kCancelled = 1,
  kInvalidArgument = 3,
  kDeadlineExceeded = 4,
  kNotFound = 5,
  kFailedPrecondition = 9,
  kAborted = 10,
  kOutOfRange = 11,
  kInternal = 13,
  kUnavailable = 14,
  kResourceExhausted = 8,
  kPermissionDenied = 7,
  kUnauthenticated = 16,
};

/// "INVALID_ARGUMENT", ... (the google.rpc.Code names).
const char* code_name(Code code) noexcept;

/// A failure as every reporter (API, operation log, telemetry) states it. Message, reason and
/// field are bounded (kMaxErrorMessageBytes, kMaxErrorTokenBytes) so that no input echoed in an
/// error can grow a status, a trailer or the stored log.
struct ErrorReport {
  Code code = Code::kInternal;
  std::string reason;   ///< stable UPPER_SNAKE
  std::string message;  ///< "[REASON] text"
  std::string field;    ///< request field at fault, empty if none
  bool has_range = false;
  double lo = 0.0;
  double hi = 0.0;
  std::string running_operation;  ///< MOTION_IN_PROGRESS only
  std::string running_operation_id;
};

inline constexpr std::size_t kMaxErrorMessageBytes = 1024;
inline constexpr std::size_t kMaxErrorTokenBytes = 128;

/// Cuts text to at most max_bytes without splitting a UTF-8 sequence; marks a cut with "...".
std::string bounded_text(const std::string& text, std::size_t max_bytes);

/// Classifies an exception. `deadline_passed` turns Cancelled into DEADLINE_EXCEEDED. Never throws.
ErrorReport describe_error(const std::exception_ptr& error, bool deadline_passed) noexcept;

}  // namespace spg
