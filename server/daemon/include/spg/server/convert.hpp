#pragma once
// Conversions between core value types and spg.v1 messages (both directions where stored
// messages are used again by the core).
#include <vector>

#include "spg/core/classify.hpp"
#include "spg/core/planner.hpp"
#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/v1/gripper.pb.h"
#include "spg/v1/model.pb.h"
#include "spg/v1/profile.pb.h"

namespace spg::server {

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

}  // namespace spg::server
