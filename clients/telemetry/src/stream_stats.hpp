#pragma once
// --stats of one topic: received count, rate, sequence gaps per gripper id, latency.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace spg::telemetry_cli {

class StreamStats {
 public:
  explicit StreamStats(std::string topic) : topic_(std::move(topic)) {}

  /// One received sample of `gripper_id` with its sequence number and one-way latency in ns
  /// (NaN if unknown).
  void add(const std::string& gripper_id, uint64_t sequence, double latency_ns);

  uint64_t received() const { return received_; }
  /// Summary line: JSON ({"topic":"stats",...}) or human.
  std::string summary(bool json) const;

 private:
  using Clock = std::chrono::steady_clock;
  std::string topic_;
  uint64_t received_ = 0;
  uint64_t gaps_ = 0;       ///< jumps forward by more than one
  uint64_t missing_ = 0;    ///< samples the jumps skipped
  uint64_t reordered_ = 0;  ///< older or repeated sequence numbers
  std::map<std::string, uint64_t> last_sequence_;
  Clock::time_point first_{}, last_{};
  std::vector<double> latency_ns_;
};

/// One-way latency of a sample stamped `timestamp_ns` in `clock` ("realtime" or "monotonic"),
/// else from the DDS source timestamp (realtime). ns; NaN if neither is usable.
double latency_ns(int64_t timestamp_ns, const char* clock, int64_t source_timestamp_ns);

}  // namespace spg::telemetry_cli
