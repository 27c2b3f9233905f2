#pragma once
// One line per sample: JSON (field names and enumerator names as in proto/dds/telemetry.idl, plus
// "topic") or a short human line.
#include <string>

#include "telemetry.h"

namespace spg::telemetry_cli {

/// The state topic is read in its v2 form (spg_gripper_state_v2: GripperState2, with the lease).
std::string format_state(const spg_dds_GripperState2& s, bool json);
std::string format_event(const spg_dds_OperationEvent& e, bool json);
std::string format_profile(const spg_dds_StiffnessProfile& p, bool json);

const char* state_name(spg_dds_GripperStateKind k);
const char* event_name(spg_dds_OperationEventKind k);

}  // namespace spg::telemetry_cli
