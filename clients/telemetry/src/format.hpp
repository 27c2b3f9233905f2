#pragma once
// One line per sample: JSON (field names and enumerator names as in proto/dds/telemetry.idl, plus
// "topic") or a short human line.
#include <string>

#include "telemetry.h"

namespace spg::telemetry_cli {

std::string format_state(const spg_dds_GripperState& s, bool json);
std::string format_event(const spg_dds_OperationEvent& e, bool json);
std::string format_profile(const spg_dds_StiffnessProfile& p, bool json);

const char* state_name(spg_dds_GripperStateKind k);
const char* event_name(spg_dds_OperationEventKind k);

}  // namespace spg::telemetry_cli
