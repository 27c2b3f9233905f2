#pragma once
// The one actuation owner: at most one motion at a time, a Stop that interrupts it from any thread,
// and a snapshot of what is running that reads never wait for.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "spg/drivers/driver.hpp"

namespace spg::server {

struct ActuationSnapshot {
  std::string operation;     ///< running motion's name, empty when idle
  std::string operation_id;
  std::uint32_t step_index = 0;
  std::uint32_t step_count = 0;
  bool holding = false;      ///< a grasp holds pressure
  double commanded_pressure_kpa = 0.0;
};

class ActuationOwner {
 public:
  explicit ActuationOwner(drivers::Driver& driver) : driver_(driver) {}

  /// Holds the gripper for one motion; releases it on destruction.
  class Motion {
   public:
    Motion(const Motion&) = delete;
    Motion& operator=(const Motion&) = delete;
    Motion(Motion&& other) noexcept;
    ~Motion();
    /// True once Stop() interrupted this motion.
    bool stopped() const noexcept;
    void set_progress(std::uint32_t index, std::uint32_t count) noexcept;
    /// Commands a pressure (tracked for the state); throws the driver's failure as spg errors.
    void set_pressure_kpa(double pressure_kpa);
    /// Records a pressure commanded through a procedure (e.g. drivers::settle_at).
    void note_commanded(double pressure_kpa) noexcept;
    /// Vents and records it; throws on a driver failure.
    void vent();
    void set_holding(bool holding) noexcept;
    const std::string& id() const noexcept { return id_; }

   private:
    friend class ActuationOwner;
    Motion(ActuationOwner* owner, std::uint64_t generation, std::string id)
        : owner_(owner), generation_(generation), id_(std::move(id)) {}
    ActuationOwner* owner_;
    std::uint64_t generation_;
    std::string id_;
  };

  /// Starts a motion. Throws MotionInProgress (ABORTED) naming the running one.
  Motion begin(const std::string& name, const std::string& operation_id);
  /// Vents now (from any thread, while a motion runs too) and interrupts the running motion.
  /// Returns the interrupted operation's name (empty if none). Throws Unavailable if venting failed.
  std::string stop();
  ActuationSnapshot snapshot() const;
  drivers::Driver& driver() noexcept { return driver_; }

 private:
  void end(std::uint64_t generation) noexcept;

  drivers::Driver& driver_;
  mutable std::mutex mutex_;
  ActuationSnapshot state_;
  bool busy_ = false;
  std::uint64_t generation_ = 0;
  std::atomic<std::uint64_t> stopped_generation_{0};
};

/// Throws the spg error matching a failed driver status (UNAVAILABLE for device failures,
/// INVALID_ARGUMENT / OUT_OF_RANGE for refused commands, FAILED_PRECONDITION when not active).
void throw_if_failed(const drivers::Status& status, const std::string& what);

}  // namespace spg::server
