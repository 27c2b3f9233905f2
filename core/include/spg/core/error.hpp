#pragma once
// One exception root for the whole product, with thin leaves. Every error carries a stable,
// machine-readable UPPER_SNAKE reason (e.g. "PRESSURE_OUT_OF_RANGE") and a human message.
// The server maps each leaf to one canonical gRPC status code.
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

/// Malformed or non-physical input (NaN, negative pressure, empty table, bad file). -> INVALID_ARGUMENT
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
/// The system is not in a state that allows the operation (no model, no profile). -> FAILED_PRECONDITION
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

}  // namespace spg
