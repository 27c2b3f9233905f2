#pragma once
// Private to the domain's sources: the operation log around every logged operation.
#include <spdlog/spdlog.h>

#include "spg/core/error.hpp"
#include "spg/domain/controller.hpp"

namespace spg::domain {

struct Controller::Op {
  std::string id;
  std::string name;
  std::string peer;
  std::string result_id;
  bool closed = false;  ///< closed OK by the storage together with its result
  /// Written once, at its end (an operation that stores nothing): one statement, not two.
  bool recorded_at_end = false;
  std::int64_t start_ms = 0;
};

/// Logs the operation (SQLite log, spdlog, event sink) around body(op); rethrows failures. The
/// failure is described once (describe_error) for the log, last_error and the sink, bounded in
/// size whatever the input was. With record_at_end (an operation that stores nothing, such as a
/// dry-run plan) its log row is recorded once at the end instead of opened and closed, and the
/// storage writes it behind the call (Storage::record_operation).
template <typename Body>
auto Controller::logged(const std::string& name, const CallContext& ctx, bool record_at_end,
                        Body&& body) {
  Op op;
  op.id = record_at_end ? storage_.reserve_operation() : storage_.begin_operation(name);
  op.name = name;
  op.peer = ctx.peer;
  op.recorded_at_end = record_at_end;
  op.start_ms = storage::now_unix_ms();
  const auto finish = [&](const std::string& code, const std::string& reason,
                          const std::string& message) {
    if (op.recorded_at_end)
      storage_.record_operation(op.id, name, op.start_ms, code, reason, message, op.result_id);
    else
      storage_.finish_operation(op.id, code, reason, message, op.result_id);
  };
  spdlog::info("{} {} started (peer {})", op.id, name, ctx.peer);
  if (sink_) sink_->operation(OpEvent::kStarted, op.id, name, ctx.peer, 0, 0, "");
  try {
    auto result = body(op);
    if (!op.closed) finish("OK", "", "");
    spdlog::info("{} {} completed {}", op.id, name, op.result_id);
    if (sink_) sink_->operation(OpEvent::kCompleted, op.id, name, ctx.peer, 0, 0, "");
    return result;
  } catch (...) {
    const ErrorReport e = describe_error(std::current_exception(), ctx.is_past_deadline());
    try {
      finish(code_name(e.code), e.reason, e.message);
    } catch (const std::exception& x) {
      spdlog::error("{}: cannot log the failure: {}", op.id, x.what());
    }
    spdlog::warn("{} {} failed: {} {}", op.id, name, code_name(e.code), e.message);
    set_last_error(e.message);
    if (sink_) {
      const bool cancelled = e.code == Code::kCancelled || e.code == Code::kDeadlineExceeded;
      sink_->operation(cancelled ? OpEvent::kCancelled : OpEvent::kFailed, op.id, name, ctx.peer, 0,
                       0, e.message);
    }
    throw;
  }
}

}  // namespace spg::domain
