#include "spg/server/supervisor.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

namespace spg::server {

double Backoff::next(double previous_s) const {
  return previous_s <= 0.0 ? initial_s : std::min(max_s, previous_s * 2.0);
}

DriverSupervisor::DriverSupervisor(Attempt attempt, Backoff backoff, double poll_s, Wait wait)
    : attempt_(std::move(attempt)), backoff_(backoff), poll_s_(poll_s), wait_(std::move(wait)) {
  thread_ = std::thread([this] { run(); });
}

DriverSupervisor::~DriverSupervisor() { stop(); }

void DriverSupervisor::stop() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool DriverSupervisor::wait_for(double seconds) {
  if (wait_) {
    if (!wait_(seconds)) return false;
    std::lock_guard<std::mutex> lock(m_);
    return !stop_;
  }
  std::unique_lock<std::mutex> lock(m_);
  return !cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stop_; });
}

void DriverSupervisor::run() {
  double delay = 0.0;  // the back-off after the last failed attempt
  int failures = 0;
  while (wait_for(delay > 0.0 ? delay : poll_s_)) {
    const domain::RecoveryResult r = attempt_();
    switch (r.outcome) {
      case domain::RecoveryOutcome::kNotNeeded:
      case domain::RecoveryOutcome::kBusy:
        delay = 0.0;
        failures = 0;
        break;
      case domain::RecoveryOutcome::kRecovered:
        spdlog::info("driver recovered after {} failed attempt(s): active again", failures);
        delay = 0.0;
        failures = 0;
        break;
      case domain::RecoveryOutcome::kFailed:
        ++failures;
        delay = backoff_.next(delay);
        spdlog::warn("driver recovery attempt {} failed: [{}] {}; next in {} s", failures, r.reason,
                     r.detail, delay);
        break;
    }
  }
}

}  // namespace spg::server
