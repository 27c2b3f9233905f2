#include "spg/server/status.hpp"

#include "spg/v1/support/status_names.hpp"

#include <chrono>
#include <new>

namespace spg::server {
namespace {

StatusInfo make(grpc::StatusCode code, const std::string& reason, const std::string& text) {
  StatusInfo info;
  info.code = code;
  info.message = "[" + reason + "] " + text;
  info.detail.set_reason(reason);
  info.detail.set_domain("spg.v1");
  return info;
}

grpc::StatusCode code_of(const Error& e, bool deadline) {
  if (dynamic_cast<const InvalidArgument*>(&e)) return grpc::StatusCode::INVALID_ARGUMENT;
  if (dynamic_cast<const OutOfRange*>(&e)) return grpc::StatusCode::OUT_OF_RANGE;
  if (dynamic_cast<const NotFound*>(&e)) return grpc::StatusCode::NOT_FOUND;
  if (dynamic_cast<const FailedPrecondition*>(&e)) return grpc::StatusCode::FAILED_PRECONDITION;
  if (dynamic_cast<const Aborted*>(&e)) return grpc::StatusCode::ABORTED;
  if (dynamic_cast<const Unavailable*>(&e)) return grpc::StatusCode::UNAVAILABLE;
  if (dynamic_cast<const Cancelled*>(&e))
    return deadline ? grpc::StatusCode::DEADLINE_EXCEEDED : grpc::StatusCode::CANCELLED;
  return grpc::StatusCode::INTERNAL;
}

}  // namespace

StatusInfo status_from_exception(const std::exception_ptr& error, bool deadline) noexcept {
  try {
    try {
      std::rethrow_exception(error);
    } catch (const Error& e) {
      StatusInfo info = make(code_of(e, deadline), e.reason(), e.what());
      if (const auto* f = dynamic_cast<const FieldTag*>(&e)) info.detail.set_field(f->field());
      if (const auto* r = dynamic_cast<const OutOfRange*>(&e)) {
        info.detail.mutable_range()->set_lo(r->lo());
        info.detail.mutable_range()->set_hi(r->hi());
      }
      if (const auto* m = dynamic_cast<const MotionInProgress*>(&e)) {
        info.detail.set_running_operation(m->operation());
        info.detail.set_running_operation_id(m->operation_id());
      }
      return info;
    } catch (const std::bad_alloc&) {
      return make(grpc::StatusCode::RESOURCE_EXHAUSTED, "OUT_OF_MEMORY", "out of memory");
    } catch (const std::exception& e) {
      return make(grpc::StatusCode::INTERNAL, "INTERNAL", e.what());
    } catch (...) {
      return make(grpc::StatusCode::INTERNAL, "INTERNAL", "unknown exception");
    }
  } catch (...) {
    StatusInfo info;  // building the detail itself failed (allocation)
    info.code = grpc::StatusCode::INTERNAL;
    return info;
  }
}

grpc::Status to_grpc_status(const StatusInfo& info, grpc::ServerContext* ctx) noexcept {
  try {
    if (ctx != nullptr) ctx->AddTrailingMetadata(kErrorTrailerKey, info.detail.SerializeAsString());
    return grpc::Status(info.code, info.message);
  } catch (...) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "failed to build the error status");
  }
}

const char* code_name(grpc::StatusCode code) noexcept { return v1::status_code_name(code); }

bool deadline_passed(const grpc::ServerContext* ctx) noexcept {
  return ctx != nullptr && std::chrono::system_clock::now() >= ctx->deadline();
}

}  // namespace spg::server
