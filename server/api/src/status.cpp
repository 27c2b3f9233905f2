#include "spg/api/status.hpp"

#include <chrono>

namespace spg::api {

StatusInfo status_from_exception(const std::exception_ptr& error, bool deadline) noexcept {
  StatusInfo info;
  try {
    const ErrorReport e = describe_error(error, deadline);
    info.code = static_cast<grpc::StatusCode>(static_cast<int>(e.code));
    info.message = e.message;
    info.detail.set_reason(e.reason);
    info.detail.set_domain("spg.v1");
    info.detail.set_field(e.field);
    if (e.has_range) {
      info.detail.mutable_range()->set_lo(e.lo);
      info.detail.mutable_range()->set_hi(e.hi);
    }
    info.detail.set_running_operation(e.running_operation);
    info.detail.set_running_operation_id(e.running_operation_id);
  } catch (...) {
    info = StatusInfo{};  // building the detail itself failed (allocation)
    info.code = grpc::StatusCode::INTERNAL;
  }
  return info;
}

grpc::Status to_grpc_status(const StatusInfo& info, grpc::ServerContext* ctx) noexcept {
  try {
    if (ctx != nullptr) ctx->AddTrailingMetadata(kErrorTrailerKey, info.detail.SerializeAsString());
    if (info.code == grpc::StatusCode::OK) return grpc::Status::OK;
    // gRPC sends the third argument as the `grpc-status-details-bin` trailer.
    return grpc::Status(info.code, info.message, standard_status(info).SerializeAsString());
  } catch (...) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "failed to build the error status");
  }
}

bool deadline_passed(const grpc::ServerContext* ctx) noexcept {
  return ctx != nullptr && std::chrono::system_clock::now() >= ctx->deadline();
}

}  // namespace spg::api
