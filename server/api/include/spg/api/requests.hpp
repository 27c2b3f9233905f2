#pragma once
// One converter per message between the wire (spg.v1) and the domain's commands and results.
// Request converters validate what is a property of the wire message itself (a missing oneof,
// bounded strings and repeated fields, "0 means default", a CSV that does not parse) and throw
// InvalidField naming the field; the domain validates against the configuration (limits).
#include <cstddef>
#include <string>
#include <vector>

#include "spg/domain/camera.hpp"
#include "spg/domain/types.hpp"
#include "spg/v1/gripper.pb.h"

namespace spg::api {

/// Bounds of request fields (docs/api.md, "Limits").
inline constexpr std::size_t kMaxNameBytes = 256;  ///< names, labels, ids
inline constexpr std::size_t kMaxTableBytes = std::size_t{4} * 1024 * 1024;
inline constexpr std::size_t kMaxGridValues = 1000;
/// The largest request spgd receives (CalibrateCamera's image pairs; gRPC's default is 4 MiB).
inline constexpr std::size_t kMaxRequestBytes = std::size_t{64} * 1024 * 1024;
inline constexpr std::size_t kMaxImagePairs = 200;

domain::FitCommand to_command(const v1::FitSPAModelRequest& request);
domain::SenseCommand to_command(const v1::SenseStiffnessRequest& request);
domain::GraspCommand to_command(const v1::GraspRequest& request);
/// A missing source or board, too many pairs, empty images: InvalidField; 0 = defaults.
domain::CalibrateCameraCommand to_command(const v1::CalibrateCameraRequest& request);
/// The templates of an ImportTemplate table.
std::vector<StiffnessTemplate> templates_of(const v1::ImportTemplateRequest& request);
/// A page request; `legacy_limit` is the older `limit` field (used when page_size is 0).
domain::PageRequest page_of(std::uint32_t page_size, const std::string& page_token,
                            std::uint32_t legacy_limit = 0);
/// Refuses an id, label or name longer than kMaxNameBytes.
const std::string& bounded(const std::string& field, const std::string& value);

v1::FitSPAModelResponse to_response(const domain::FitOutcome& outcome);
v1::SenseStiffnessResponse to_response(const domain::SenseOutcome& outcome);
v1::GraspResponse to_response(const domain::GraspResult& result);
v1::CalibrateCameraResponse to_response(const domain::CalibrateCameraOutcome& outcome);
v1::ReleaseResponse to_response(const domain::ReleaseResult& result);
v1::StopResponse to_response(const domain::StopResult& result);
v1::GripperState to_proto(const domain::GripperStatus& status);
v1::GetInfoResponse to_proto(const domain::DaemonInfo& info);
v1::OperationProgress to_proto(const domain::Progress& progress);

}  // namespace spg::api
