#pragma once
// The one place where exceptions become gRPC statuses. Every failure is described once by
// spg::describe_error (canonical code, stable reason, bounded message); this maps it to a
// grpc::Status whose message starts with "[REASON] ", carries a serialised google.rpc.Status
// (code, message, details: google.rpc.ErrorInfo, google.rpc.BadRequest when a field is named, and
// the spg.v1.ErrorDetail, each in an Any) as its binary error details, which gRPC sends in the
// standard trailer `grpc-status-details-bin`, and attaches the same spg.v1.ErrorDetail in the
// trailing metadata key `spg-error-bin` (kept for current clients).
#include <grpcpp/grpcpp.h>

#include <exception>
#include <utility>

#include "google/rpc/status.pb.h"
#include "spg/core/error.hpp"
#include "spg/v1/error.pb.h"

namespace spg::api {

inline constexpr char kErrorTrailerKey[] = "spg-error-bin";
/// The standard trailer gRPC fills from grpc::Status::error_details().
inline constexpr char kStatusDetailsTrailerKey[] = "grpc-status-details-bin";
/// google.rpc.ErrorInfo.domain of every spgd error.
inline constexpr char kErrorInfoDomain[] = "spg";

/// A failure as the API reports it.
struct StatusInfo {
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::string message;  ///< "[REASON] text"
  v1::ErrorDetail detail;
};

/// Maps an exception to its canonical code and detail. Never throws.
StatusInfo status_from_exception(const std::exception_ptr& error, bool deadline_passed) noexcept;

/// The standard google.rpc.Status of a failure: code, message, then ErrorInfo {reason, domain
/// "spg", metadata field / range_lo / range_hi / running_operation / running_operation_id when
/// set}, BadRequest {one violation: field, message} when a field is named, and the ErrorDetail.
google::rpc::Status standard_status(const StatusInfo& info);

/// Builds the grpc::Status (with the standard details) and (when ctx is given) attaches the
/// ErrorDetail trailer.
grpc::Status to_grpc_status(const StatusInfo& info, grpc::ServerContext* ctx) noexcept;

/// True when the call's deadline has passed.
bool deadline_passed(const grpc::ServerContext* ctx) noexcept;

/// Runs one RPC body: any exception becomes its status. The body converts, calls, converts.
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

}  // namespace spg::api
