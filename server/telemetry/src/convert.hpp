#pragma once
// Plain C++ telemetry values -> the IDL's generated C structs (proto/dds/telemetry.idl).
#include <cstdint>
#include <string>
#include <vector>

#include "spg/telemetry/telemetry.hpp"
#include "telemetry.h"

namespace spg::telemetry {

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
