#include "spg/server/actuation.hpp"

#include <spdlog/spdlog.h>

#include "spg/core/error.hpp"
#include "spg/server/status.hpp"

namespace spg::server {

void throw_if_failed(const drivers::Status& status, const std::string& what) {
  if (status.ok) return;
  const std::string msg = what + ": " + status.detail;
  const std::string& r = status.reason;
  if (r == "PRESSURE_OUT_OF_LIMITS") throw InvalidArgument(r, msg);
  if (r == "INVALID_PRESSURE" || r == "RIG_OUT_OF_RANGE" || r == "PRESSURE_NOT_RECORDED")
    throw InvalidArgument(r, msg);
  if (r == "NO_RIG" || r == "NO_CAMERA" || r == "NOT_ACTIVE") throw FailedPrecondition(r, msg);
  throw Unavailable(r.empty() ? "DEVICE_ERROR" : r, msg);
}

ActuationOwner::Motion::Motion(Motion&& other) noexcept
    : owner_(other.owner_), generation_(other.generation_), id_(std::move(other.id_)) {
  other.owner_ = nullptr;
}

ActuationOwner::Motion::~Motion() {
  if (owner_ != nullptr) owner_->end(generation_);
}

bool ActuationOwner::Motion::stopped() const noexcept {
  return owner_ != nullptr && owner_->stopped_generation_.load() == generation_;
}

void ActuationOwner::Motion::set_progress(std::uint32_t index, std::uint32_t count) noexcept {
  std::lock_guard<std::mutex> lock(owner_->mutex_);
  owner_->state_.step_index = index;
  owner_->state_.step_count = count;
}

void ActuationOwner::Motion::set_pressure_kpa(double pressure_kpa) {
  if (stopped()) throw Aborted("STOPPED", "the motion was interrupted by Stop");
  throw_if_failed(owner_->driver_.set_pressure_kpa(pressure_kpa), "set pressure");
  std::lock_guard<std::mutex> lock(owner_->mutex_);
  owner_->state_.commanded_pressure_kpa = pressure_kpa;
}

void ActuationOwner::Motion::note_commanded(double pressure_kpa) noexcept {
  std::lock_guard<std::mutex> lock(owner_->mutex_);
  owner_->state_.commanded_pressure_kpa = pressure_kpa;
}

void ActuationOwner::Motion::vent() {
  const auto status = owner_->driver_.vent();
  {
    std::lock_guard<std::mutex> lock(owner_->mutex_);
    owner_->state_.commanded_pressure_kpa = 0.0;
    owner_->state_.holding = false;
  }
  throw_if_failed(status, "vent");
}

void ActuationOwner::Motion::set_holding(bool holding) noexcept {
  std::lock_guard<std::mutex> lock(owner_->mutex_);
  owner_->state_.holding = holding;
}

ActuationOwner::Motion ActuationOwner::begin(const std::string& name,
                                             const std::string& operation_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (busy_) throw MotionInProgress(state_.operation, state_.operation_id);
  busy_ = true;
  ++generation_;
  state_.operation = name;
  state_.operation_id = operation_id;
  state_.step_index = 0;
  state_.step_count = 0;
  return Motion(this, generation_, operation_id);
}

void ActuationOwner::end(std::uint64_t generation) noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  if (generation != generation_) return;
  busy_ = false;
  state_.operation.clear();
  state_.operation_id.clear();
  state_.step_index = 0;
  state_.step_count = 0;
}

std::string ActuationOwner::stop() {
  std::string interrupted;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) {
      interrupted = state_.operation;
      stopped_generation_.store(generation_);
    }
    state_.holding = false;
    state_.commanded_pressure_kpa = 0.0;
  }
  // The driver serialises its calls: this waits at most for one short call (one frame).
  const auto status = driver_.vent();
  if (!status.ok) spdlog::error("Stop: vent failed: {} {}", status.reason, status.detail);
  throw_if_failed(status, "vent");
  return interrupted;
}

ActuationSnapshot ActuationOwner::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

}  // namespace spg::server
