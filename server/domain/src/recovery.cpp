// Controller::recover_driver: bringing a driver back from its error state (spg/server/supervisor).
#include <spdlog/spdlog.h>

#include "spg/domain/controller.hpp"

namespace spg::domain {

RecoveryResult Controller::recover_driver() noexcept {
  RecoveryResult r;
  try {
    const drivers::DriverState state = driver_.state();
    if (state != drivers::DriverState::kError && state != drivers::DriverState::kInactive) return r;
    const procedures::ActuationSnapshot snap = owner_.snapshot();
    if (!snap.operation.empty()) {
      r.outcome = RecoveryOutcome::kBusy;  // the motion fails on its own; recover after it
      return r;
    }
    if (snap.holding) vent_now();  // the grasp did not survive the failure: not holding any more
    drivers::Status s =
        state == drivers::DriverState::kError ? driver_.configure() : drivers::Status::success();
    if (s.ok) s = driver_.activate();
    if (!s.ok) {
      r.outcome = RecoveryOutcome::kFailed;
      r.reason = s.reason;
      r.detail = s.detail;
      return r;
    }
    measurement_.clear();
    r.outcome = RecoveryOutcome::kRecovered;
  } catch (const std::exception& e) {
    r.outcome = RecoveryOutcome::kFailed;
    r.reason = "RECOVERY_FAILED";
    r.detail = e.what();
  }
  return r;
}

}  // namespace spg::domain
