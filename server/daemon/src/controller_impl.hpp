#pragma once
// Private to the controller's sources: the operation log wrapper.
#include <spdlog/spdlog.h>

#include "spg/server/controller.hpp"
#include "spg/server/status.hpp"

namespace spg::server {

struct Controller::Op {
  std::string id;
  std::string name;
  std::string result_id;
};

/// Logs the operation (SQLite log, spdlog, event sink) around body(op); rethrows failures.
template <typename Body>
auto Controller::logged(const std::string& name, const CallContext& ctx, Body&& body) {
  Op op{storage_.begin_operation(name), name, {}};
  spdlog::info("{} {} started (peer {})", op.id, name, ctx.peer);
  if (sink_) sink_->operation(OpEvent::kStarted, op.id, name, ctx.peer, 0, 0, "");
  try {
    auto result = body(op);
    storage_.finish_operation(op.id, "OK", "", "", op.result_id);
    spdlog::info("{} {} completed {}", op.id, name, op.result_id);
    if (sink_) sink_->operation(OpEvent::kCompleted, op.id, name, ctx.peer, 0, 0, "");
    return result;
  } catch (...) {
    const StatusInfo info = status_from_exception(std::current_exception(), ctx.deadline_passed());
    try {
      storage_.finish_operation(op.id, code_name(info.code), info.detail.reason(), info.message,
                                op.result_id);
    } catch (const std::exception& e) {
      spdlog::error("{}: cannot log the failure: {}", op.id, e.what());
    }
    spdlog::warn("{} {} failed: {} {}", op.id, name, code_name(info.code), info.message);
    {
      std::lock_guard<std::mutex> lock(error_mutex_);
      last_error_ = info.message;
    }
    if (sink_) {
      const bool cancelled = info.code == grpc::StatusCode::CANCELLED ||
                             info.code == grpc::StatusCode::DEADLINE_EXCEEDED;
      sink_->operation(cancelled ? OpEvent::kCancelled : OpEvent::kFailed, op.id, name, ctx.peer,
                       0, 0, info.message);
    }
    throw;
  }
}

}  // namespace spg::server
