#pragma once
// Brings a failed driver back: while the driver is in its error state (a device lost: DEVICE_LOST,
// CAMERA_LOST, ...) the supervisor asks the domain to reconfigure and reactivate it, with a
// back-off (0.2 s doubling to 5 s) between failed attempts, and never while a motion runs. Reads
// keep being served meanwhile; motions fail UNAVAILABLE with the driver's reason until it is back.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "spg/domain/controller.hpp"

namespace spg::server {

struct Backoff {
  double initial_s = 0.2;
  double max_s = 5.0;
  /// The wait after a failed attempt that followed a wait of `previous_s` (0: the first).
  double next(double previous_s) const;
};

class DriverSupervisor {
 public:
  using Attempt = std::function<domain::RecoveryResult()>;
  /// Waits `seconds` or until stopped; returns false when stopped. Default: a condition variable.
  using Wait = std::function<bool(double seconds)>;

  /// Starts the thread. `poll_s`: how often the driver's state is looked at.
  explicit DriverSupervisor(Attempt attempt, Backoff backoff = {}, double poll_s = 0.05,
                            Wait wait = {});
  ~DriverSupervisor();  ///< stop()
  DriverSupervisor(const DriverSupervisor&) = delete;
  DriverSupervisor& operator=(const DriverSupervisor&) = delete;

  /// Ends the thread (an attempt under way finishes first). Idempotent.
  void stop();

 private:
  void run();
  bool wait_for(double seconds);

  Attempt attempt_;
  Backoff backoff_;
  double poll_s_;
  Wait wait_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace spg::server
