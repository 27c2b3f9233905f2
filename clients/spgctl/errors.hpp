#pragma once
// Failures as spgctl reports them. With --json, stderr carries exactly one JSON object (one line):
//   {"code": "OUT_OF_RANGE", "code_number": 11, "reason": "PRESSURE_OUT_OF_RANGE",
//    "message": "<text without the [REASON] prefix>", "details": [ ... ]}
// details: the google.rpc.Status details of the `grpc-status-details-bin` trailer in proto3 JSON
// ({"@type": "type.googleapis.com/google.rpc.ErrorInfo", ...}, google.rpc.BadRequest,
// spg.v1.ErrorDetail); only the ErrorDetail when the server sent no standard details (none when
// the call never reached a server). Failures on this side use code "USAGE_ERROR" or "LOCAL_ERROR"
// (code_number 0, reason "", details []).
#include <string>

#include "app.hpp"
#include "spg/client/client.hpp"

namespace spg::ctl {

/// The JSON object of a failed call (one line, no trailing newline).
std::string error_json(const client::RpcError& error);

/// The JSON object of a failure on this side.
std::string local_error_json(const std::string& code, const std::string& message);

/// Writes a failure on this side to ctx.err: JSON with --json, else "spgctl: message".
void report_local_error(Context& ctx, const std::string& code, const std::string& message);

}  // namespace spg::ctl
