#pragma once
// The control lease: at most one identity at a time may command motions and model changes.
// A holder keeps it by retaining it within its timeout; a lease not retained expires. Expiry is
// evaluated lazily on the injected monotonic clock (no timer thread): nothing is done to the
// gripper when a lease expires (a held grasp stays held), but no new motion is accepted until a
// client acquires the lease again. Stop is never subject to the lease (server/api's rule table).
//
// Failures are spg::FailedPrecondition naming the holder (reasons LEASE_HELD, LEASE_REQUIRED,
// LEASE_NOT_HELD, LEASE_EXPIRED). Thread-safe.
#include <chrono>
#include <functional>
#include <mutex>
#include <string>

namespace spg::access {

using LeaseClock = std::function<std::chrono::steady_clock::time_point()>;

struct Lease {
  std::string id;  ///< 128 random bits, hex; what a holder passes with each call
  std::string holder;
  std::chrono::milliseconds remaining{0};  ///< until expiry, at the time of the answer
};

/// What GetState reports.
struct LeaseStatus {
  bool held = false;     ///< someone holds it (expired or not)
  bool expired = false;  ///< the holder did not retain it in time
  std::string holder;
  std::chrono::milliseconds remaining{0};  ///< 0 when expired or not held
};

class LeaseManager {
 public:
  /// clock: monotonic time (empty: std::chrono::steady_clock::now).
  explicit LeaseManager(std::chrono::milliseconds timeout, LeaseClock clock = {});

  std::chrono::milliseconds timeout() const noexcept { return timeout_; }

  /// A new lease for `who`; LEASE_HELD while another live lease exists (also one of `who`).
  Lease acquire(const std::string& who);
  /// Extends the lease `id` of `who` by the timeout.
  Lease retain(const std::string& who, const std::string& id);
  /// Gives the lease `id` of `who` back (also an expired one).
  void give_back(const std::string& who, const std::string& id);
  /// A new lease for `who` whoever held it (admin). Returns the previous holder ("" if none).
  Lease take(const std::string& who, std::string* previous_holder = nullptr);
  /// Throws unless `id` is the live lease of `who` (the check of every motion).
  void require(const std::string& who, const std::string& id) const;

  LeaseStatus status() const;
  /// The same as status() for the telemetry thread, without the lock that require() (every
  /// motion) and GetState take: a copy kept under a lock of its own, written only when the lease
  /// changes (acquire, retain, give_back, take). Expiry is evaluated at the call, as status() does.
  LeaseStatus snapshot() const;

 private:
  std::chrono::steady_clock::time_point now() const;
  /// The lease `id` of `who`, live; throws otherwise. Caller holds mutex_.
  void check_locked(const std::string& who, const std::string& id, bool allow_expired) const;
  Lease issue_locked(const std::string& who);
  /// Copies the lease into the snapshot. Caller holds mutex_ (order: mutex_, then snapshot_mutex_).
  void publish_locked();

  std::chrono::milliseconds timeout_;
  LeaseClock clock_;
  mutable std::mutex mutex_;
  std::string id_;  ///< empty: nobody holds it
  std::string holder_;
  std::chrono::steady_clock::time_point expires_{};

  mutable std::mutex snapshot_mutex_;  ///< guards the three snap_ members only
  bool snap_held_ = false;
  std::string snap_holder_;
  std::chrono::steady_clock::time_point snap_expires_{};
};

}  // namespace spg::access
