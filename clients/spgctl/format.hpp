#pragma once
// Human rendering of spg.v1 messages shared by several subcommands.
#include <google/protobuf/timestamp.pb.h>

#include <ostream>
#include <string>

#include "spg/v1/gripper.pb.h"

namespace spg::ctl {

std::string time_text(const google::protobuf::Timestamp& time);  ///< UTC ISO 8601, "-" if unset
std::string state_kind_text(v1::GripperStateKind kind);          ///< "idle", "busy", ...
std::string outcome_text(v1::GraspOutcome outcome);              ///< "converged", ...

void print_model(std::ostream& out, const v1::SpaModel& model);
void print_rejected(std::ostream& out,
                    const google::protobuf::RepeatedPtrField<v1::RejectedPoint>& points);
void print_profile(std::ostream& out, const v1::StiffnessProfile& profile);
void print_classification(std::ostream& out, const v1::Classification& classification);
void print_template(std::ostream& out, const v1::StiffnessTemplate& stiffness_template);

}  // namespace spg::ctl
