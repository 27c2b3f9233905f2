#pragma once
// Conversions between the core's and the domain's value types and spg.v1 messages: used by the
// storage (its blobs are spg.v1 messages) and the gRPC layer. Both directions where stored
// messages are read again.
#include <cstdint>
#include <string>
#include <vector>

#include "spg/core/classify.hpp"
#include "spg/core/planner.hpp"
#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/domain/records.hpp"
#include "spg/v1/gripper.pb.h"
#include "spg/v1/model.pb.h"
#include "spg/v1/profile.pb.h"

namespace spg::wire {

v1::SpaLine to_proto(const SpaLine& line);
v1::RejectedPoint to_proto(const RejectedPoint& point);
/// Lines only; id, source and times are the storage's.
v1::SpaModel to_proto(const SpaModel& model);
/// Throws InvalidArgument when the stored lines are not a valid model.
SpaModel from_proto(const v1::SpaModel& model);

v1::StiffnessProfile to_proto(const StiffnessProfile& profile);
StiffnessProfile from_proto(const v1::StiffnessProfile& profile);

v1::Classification to_proto(const Classification& classification);

v1::StiffnessTemplate to_proto(const StiffnessTemplate& tmpl);
StiffnessTemplate from_proto(const v1::StiffnessTemplate& tmpl);
std::vector<StiffnessTemplate> from_proto(const std::vector<v1::StiffnessTemplate>& templates);

v1::GraspPlan to_proto(const GraspPrediction& prediction);

RejectedPoint from_proto(const v1::RejectedPoint& point);
Classification from_proto(const v1::Classification& classification);

// Stored records. to_proto sets every field, ids and times included.
v1::SpaModel to_proto(const domain::StoredModel& model);
domain::StoredModel stored_model_from_proto(const v1::SpaModel& model);
v1::StiffnessProfile to_proto(const domain::StoredProfile& profile);
domain::StoredProfile stored_profile_from_proto(const v1::StiffnessProfile& profile);
v1::StiffnessTemplate to_proto(const domain::StoredTemplate& tmpl);
domain::StoredTemplate stored_template_from_proto(const v1::StiffnessTemplate& tmpl);
v1::Operation to_proto(const domain::OperationRecord& op);

/// A request's finger side (the raw enum number: proto3 keeps unknown values). UNSPECIFIED is
/// both fingers. Throws InvalidField(field, "INVALID_SIDE") for a value out of range.
domain::FingerSide finger_side_from_proto(int side, const std::string& field = "side");
v1::FingerSide to_proto(domain::FingerSide side);

/// Timestamp <-> Unix milliseconds.
void set_time(google::protobuf::Timestamp* t, std::int64_t unix_ms);
std::int64_t unix_ms(const google::protobuf::Timestamp& t);

}  // namespace spg::wire
