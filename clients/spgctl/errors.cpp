#include "errors.hpp"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace spg::ctl {
namespace {

namespace pb = google::protobuf;

std::string compact(const pb::Message& message) {
  pb::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string text;
  if (!pb::util::MessageToJsonString(message, &text, options).ok()) return {};
  return text;
}

/// "[REASON] text" -> "text".
std::string without_reason(const std::string& message) {
  if (message.size() > 2 && message[0] == '[') {
    const auto end = message.find("] ");
    if (end != std::string::npos) return message.substr(end + 2);
  }
  return message;
}

/// A JSON string literal (escaped as proto3 JSON escapes it).
std::string quoted(const std::string& text) {
  pb::Value v;
  v.set_string_value(text);
  return compact(v);
}

/// {"code", "code_number", "reason", "message", "details"} in this order.
std::string error_object(const std::string& code, int number, const std::string& reason,
                         const std::string& message, const std::string& details_json) {
  return "{\"code\":" + quoted(code) + ",\"code_number\":" + std::to_string(number) +
         ",\"reason\":" + quoted(reason) + ",\"message\":" + quoted(message) + ",\"details\":[" +
         details_json + "]}";
}

}  // namespace

std::string error_json(const client::RpcError& error) {
  // The detail types this build can print (their descriptors must be linked in).
  (void)google::rpc::ErrorInfo::descriptor();
  (void)google::rpc::BadRequest::descriptor();
  google::rpc::Status standard;
  const bool have_standard =
      !error.status_details().empty() && standard.ParseFromString(error.status_details());
  // Without standard details (an older server): the ErrorDetail, when there is one (a call that
  // never reached a server has none).
  if (!have_standard && error.detail().ByteSizeLong() > 0)
    standard.add_details()->PackFrom(error.detail());
  std::string details;
  for (const auto& any : standard.details()) {
    const std::string json = compact(any);  // empty: a type this build does not know
    if (json.empty()) continue;
    if (!details.empty()) details += ",";
    details += json;
  }
  return error_object(error.code_name(), static_cast<int>(error.code()), error.reason(),
                      without_reason(error.status_message()), details);
}

std::string local_error_json(const std::string& code, const std::string& message) {
  return error_object(code, 0, "", message, "");
}

void report_local_error(Context& ctx, const std::string& code, const std::string& message) {
  if (ctx.global.json)
    ctx.err << local_error_json(code, message) << '\n';
  else
    ctx.err << "spgctl: " << message << '\n';
}

}  // namespace spg::ctl
