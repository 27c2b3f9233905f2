#pragma once
// The one place where exceptions become gRPC statuses (style.md: viam's service_helper, but each
// error kind gets its own canonical code). Every non-OK status carries a serialized
// spg.v1.ErrorDetail in the trailing metadata key `spg-error-bin`, and a message that starts with
// "[REASON] ".
#include <grpcpp/grpcpp.h>

#include <exception>
#include <string>
#include <utility>

#include "spg/core/error.hpp"
#include "spg/v1/error.pb.h"

namespace spg::server {

inline constexpr char kErrorTrailerKey[] = "spg-error-bin";

/// Mixin naming the request field at fault; thrown through the leaves below.
class FieldTag {
 public:
  explicit FieldTag(std::string field) : field_(std::move(field)) {}
  virtual ~FieldTag() = default;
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

/// ABORTED because another motion holds the gripper.
class MotionInProgress : public Aborted {
 public:
  MotionInProgress(std::string operation, std::string operation_id)
      : Aborted("MOTION_IN_PROGRESS", "another motion is running: " + operation + " (" +
                                          operation_id + ")"),
        operation_(std::move(operation)),
        operation_id_(std::move(operation_id)) {}
  const std::string& operation() const noexcept { return operation_; }
  const std::string& operation_id() const noexcept { return operation_id_; }

 private:
  std::string operation_;
  std::string operation_id_;
};

/// A failure as the API reports it.
struct StatusInfo {
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::string message;  ///< "[REASON] text"
  v1::ErrorDetail detail;
};

/// Maps an exception to its canonical code and detail. `deadline_passed` turns Cancelled into
/// DEADLINE_EXCEEDED. Never throws.
StatusInfo status_from_exception(const std::exception_ptr& error, bool deadline_passed) noexcept;

/// Builds the grpc::Status and (when ctx is given) attaches the ErrorDetail trailer.
grpc::Status to_grpc_status(const StatusInfo& info, grpc::ServerContext* ctx) noexcept;

/// Canonical name of a code, e.g. "OUT_OF_RANGE".
const char* code_name(grpc::StatusCode code) noexcept;

/// True when the call's deadline has passed.
bool deadline_passed(const grpc::ServerContext* ctx) noexcept;

/// Runs one RPC body: any exception becomes its status. The body validates and runs.
template <typename Body>
grpc::Status run_rpc(grpc::ServerContext* ctx, Body&& body) noexcept {
  try {
    std::forward<Body>(body)();
    return grpc::Status::OK;
  } catch (...) {
    return to_grpc_status(status_from_exception(std::current_exception(), deadline_passed(ctx)),
                          ctx);
  }
}

}  // namespace spg::server
