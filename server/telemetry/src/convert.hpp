#pragma once
// Plain C++ telemetry values -> the IDL's generated C structs (proto/dds/telemetry.idl).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "spg/telemetry/telemetry.hpp"
#include "telemetry.h"

namespace spg::telemetry {

/// The numeric fields of a profile step, by name: shared by the native (spg::ProfileStep ->
/// spg_dds_ProfileStep) and the ROS 2 (spg_dds_ProfileStep -> spg_msgs ProfileStep_) conversions.
template <class Dst, class Src>
void copy_step_numbers(Dst& d, const Src& s) {
  d.pressure_kpa = s.pressure_kpa;
  d.deflection_mm = s.deflection_mm;
  d.symmetric_deflection_mm = s.symmetric_deflection_mm;
  d.left_deflection_mm = s.left_deflection_mm;
  d.right_deflection_mm = s.right_deflection_mm;
  d.deformation_mm = s.deformation_mm;
  d.force_n = s.force_n;
  d.force_ci95_n = s.force_ci95_n;
  d.left_force_n = s.left_force_n;
  d.right_force_n = s.right_force_n;
  d.force_mismatch_n = s.force_mismatch_n;
  d.stiffness_n_per_mm = s.stiffness_n_per_mm;
  d.smoothed_stiffness_n_per_mm = s.smoothed_stiffness_n_per_mm;
  d.stiffness_sigma_n_per_mm = s.stiffness_sigma_n_per_mm;
  d.accepted = s.accepted;
}

/// The fields GripperState and GripperState2 share (and their ROS 2 twins but the stamp), by
/// name; strings of the same bound on both sides.
template <class Dst, class Src>
void copy_state_fields(Dst& d, const Src& s) {
  static_assert(sizeof d.gripper_id == sizeof s.gripper_id && sizeof d.clock == sizeof s.clock &&
                sizeof d.operation_id == sizeof s.operation_id &&
                sizeof d.fault_text == sizeof s.fault_text);
  std::memcpy(d.gripper_id, s.gripper_id, sizeof d.gripper_id);
  std::memcpy(d.clock, s.clock, sizeof d.clock);
  d.sequence_number = s.sequence_number;
  std::memcpy(d.operation_id, s.operation_id, sizeof d.operation_id);
  d.commanded_pressure_kpa = s.commanded_pressure_kpa;
  d.measured_pressure_kpa = s.measured_pressure_kpa;
  d.left_deflection_mm = s.left_deflection_mm;
  d.left_deflection_valid = s.left_deflection_valid;
  d.right_deflection_mm = s.right_deflection_mm;
  d.right_deflection_valid = s.right_deflection_valid;
  d.estimated_force_n = s.estimated_force_n;
  d.fault_code = s.fault_code;
  std::memcpy(d.fault_text, s.fault_text, sizeof d.fault_text);
}

/// Copies at most N-1 bytes and terminates (bounded IDL strings are char[N]).
template <size_t N>
void copy_bounded(char (&dst)[N], const std::string& src) noexcept {
  const size_t n = src.size() < N - 1 ? src.size() : N - 1;
  src.copy(dst, n);
  dst[n] = '\0';
}

/// CLOCK_REALTIME now, in ns.
int64_t realtime_ns() noexcept;

void to_dds(const StateSample& in, const std::string& gripper_id, uint64_t sequence,
            spg_dds_GripperState* out) noexcept;
/// GripperState2: the fields of `state` (unchanged) and the lease.
void to_dds(const spg_dds_GripperState& state, const LeaseSample& lease,
            spg_dds_GripperState2* out) noexcept;
void to_dds(const OperationEvent& in, const std::string& gripper_id, uint64_t sequence,
            spg_dds_OperationEvent* out) noexcept;

/// The profile's sequences point into `steps` and `curve`, which must outlive `out`.
struct ProfileBuffers {
  std::vector<spg_dds_ProfileStep> steps;
  std::vector<spg_dds_CurvePoint> curve;
};
/// False if the profile exceeds the IDL bounds.
bool to_dds(const spg::StiffnessProfile& in, const std::string& profile_id,
            const std::string& classification, const std::string& gripper_id, uint64_t sequence,
            ProfileBuffers* buffers, spg_dds_StiffnessProfile* out);

inline constexpr size_t kMaxProfileSteps = 128;   // telemetry.idl
inline constexpr size_t kMaxProfilePoints = 256;  // telemetry.idl

}  // namespace spg::telemetry
