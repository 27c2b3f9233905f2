// google.rpc.Status of a failure (status.hpp): the standard details generic gRPC tools decode.
#include <array>
#include <charconv>
#include <string>

#include "google/rpc/error_details.pb.h"
#include "spg/api/status.hpp"

namespace spg::api {
namespace {

/// Shortest decimal text that reads back as the same double.
std::string number_text(double value) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), r.ptr);
}

}  // namespace

google::rpc::Status standard_status(const StatusInfo& info) {
  google::rpc::Status status;
  status.set_code(static_cast<int>(info.code));
  status.set_message(info.message);
  const v1::ErrorDetail& d = info.detail;

  google::rpc::ErrorInfo error_info;
  error_info.set_reason(d.reason());
  error_info.set_domain(kErrorInfoDomain);
  auto& meta = *error_info.mutable_metadata();
  if (!d.field().empty()) meta["field"] = d.field();
  if (d.has_range()) {
    meta["range_lo"] = number_text(d.range().lo());
    meta["range_hi"] = number_text(d.range().hi());
  }
  if (!d.running_operation().empty()) meta["running_operation"] = d.running_operation();
  if (!d.running_operation_id().empty()) meta["running_operation_id"] = d.running_operation_id();
  status.add_details()->PackFrom(error_info);

  if (!d.field().empty()) {
    google::rpc::BadRequest bad;
    auto* violation = bad.add_field_violations();
    violation->set_field(d.field());
    violation->set_description(info.message);
    status.add_details()->PackFrom(bad);
  }
  status.add_details()->PackFrom(d);
  return status;
}

}  // namespace spg::api
