#include "convert.hpp"

#include <ctime>

namespace spg::telemetry {

int64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

namespace {

spg_dds_GripperStateKind to_dds(GripperStateKind k) noexcept {
  switch (k) {
    case GripperStateKind::kIdle:
      return spg_dds_STATE_IDLE;
    case GripperStateKind::kSensing:
      return spg_dds_STATE_SENSING;
    case GripperStateKind::kGrasping:
      return spg_dds_STATE_GRASPING;
    case GripperStateKind::kHolding:
      return spg_dds_STATE_HOLDING;
    case GripperStateKind::kVenting:
      return spg_dds_STATE_VENTING;
    case GripperStateKind::kFault:
      return spg_dds_STATE_FAULT;
  }
  return spg_dds_STATE_FAULT;
}

spg_dds_OperationEventKind to_dds(EventKind k) noexcept {
  switch (k) {
    case EventKind::kStarted:
      return spg_dds_EVENT_STARTED;
    case EventKind::kProgress:
      return spg_dds_EVENT_PROGRESS;
    case EventKind::kCompleted:
      return spg_dds_EVENT_COMPLETED;
    case EventKind::kFailed:
      return spg_dds_EVENT_FAILED;
    case EventKind::kCancelled:
      return spg_dds_EVENT_CANCELLED;
  }
  return spg_dds_EVENT_FAILED;
}

}  // namespace

void to_dds(const StateSample& in, const std::string& gripper_id, uint64_t sequence,
            spg_dds_GripperState* out) noexcept {
  copy_bounded(out->gripper_id, gripper_id);
  if (in.timestamp_ns == 0) {
    out->timestamp_ns = realtime_ns();
    copy_bounded(out->clock, std::string("realtime"));
  } else {
    out->timestamp_ns = in.timestamp_ns;
    copy_bounded(out->clock, in.clock);
  }
  out->sequence_number = sequence;
  out->state = to_dds(in.state);
  copy_bounded(out->operation_id, in.operation_id);
  out->commanded_pressure_kpa = in.commanded_pressure_kpa;
  out->measured_pressure_kpa = in.measured_pressure_kpa;
  out->left_deflection_mm = in.left_deflection_mm;
  out->left_deflection_valid = in.left_deflection_valid;
  out->right_deflection_mm = in.right_deflection_mm;
  out->right_deflection_valid = in.right_deflection_valid;
  out->estimated_force_n = in.estimated_force_n;
  out->fault_code = in.fault_code;
  copy_bounded(out->fault_text, in.fault_text);
}

void to_dds(const spg_dds_GripperState& state, const LeaseSample& lease,
            spg_dds_GripperState2* out) noexcept {
  copy_state_fields(*out, state);
  out->timestamp_ns = state.timestamp_ns;
  out->state = state.state;
  out->lease_enabled = lease.enabled;
  out->lease_held = lease.enabled && lease.held;
  copy_bounded(out->lease_holder, out->lease_held ? lease.holder : std::string());
  out->lease_expire_time_ns = out->lease_held ? lease.expire_time_ns : 0;
  out->lease_expired = lease.enabled && lease.expired;
}

void to_dds(const OperationEvent& in, const std::string& gripper_id, uint64_t sequence,
            spg_dds_OperationEvent* out) noexcept {
  copy_bounded(out->gripper_id, gripper_id);
  out->timestamp_ns = in.timestamp_ns == 0 ? realtime_ns() : in.timestamp_ns;
  copy_bounded(out->clock, std::string("realtime"));
  out->sequence_number = sequence;
  out->kind = to_dds(in.kind);
  copy_bounded(out->operation_id, in.operation_id);
  copy_bounded(out->operation_kind, in.operation_kind);
  copy_bounded(out->client, in.client);
  out->step = in.step;
  out->step_count = in.step_count;
  copy_bounded(out->reason, in.reason);
}

bool to_dds(const spg::StiffnessProfile& in, const std::string& profile_id,
            const std::string& classification, const std::string& gripper_id, uint64_t sequence,
            ProfileBuffers* buffers, spg_dds_StiffnessProfile* out) {
  if (in.steps.size() > kMaxProfileSteps || in.curve.size() > kMaxProfilePoints) {
    return false;
  }
  copy_bounded(out->gripper_id, gripper_id);
  out->timestamp_ns = realtime_ns();
  copy_bounded(out->clock, std::string("realtime"));
  out->sequence_number = sequence;
  copy_bounded(out->profile_id, profile_id);
  copy_bounded(out->classification, classification);
  out->gap_mm = in.gap_mm;
  out->left_gap_mm = in.left_gap_mm;
  out->right_gap_mm = in.right_gap_mm;
  out->object_width_mm = in.object_width_mm;
  out->max_force_mismatch_n = in.max_force_mismatch_n;
  out->source = in.source == spg::DeflectionSource::kPerSide ? spg_dds_SOURCE_PER_SIDE
                                                             : spg_dds_SOURCE_SYMMETRIC;
  buffers->steps.assign(in.steps.size(), spg_dds_ProfileStep{});
  for (size_t i = 0; i < in.steps.size(); ++i) {
    const spg::ProfileStep& s = in.steps[i];
    spg_dds_ProfileStep& d = buffers->steps[i];
    copy_step_numbers(d, s);
    copy_bounded(d.reason, s.reason);
  }
  buffers->curve.assign(in.curve.size(), spg_dds_CurvePoint{});
  for (size_t i = 0; i < in.curve.size(); ++i) {
    const spg::CurvePoint& c = in.curve[i];
    buffers->curve[i] = spg_dds_CurvePoint{c.pressure_kpa, c.deformation_mm, c.force_n,
                                           c.stiffness_n_per_mm, c.stiffness_sigma_n_per_mm};
  }
  out->steps._maximum = out->steps._length = static_cast<uint32_t>(buffers->steps.size());
  out->steps._buffer = buffers->steps.data();
  out->steps._release = false;
  out->curve._maximum = out->curve._length = static_cast<uint32_t>(buffers->curve.size());
  out->curve._buffer = buffers->curve.data();
  out->curve._release = false;
  return true;
}

}  // namespace spg::telemetry
