#pragma once
// Detection of a second publisher of our own gripper id on the DDS domain (issue 12): a reader of
// the state topic that ignores this participant's own samples. A foreign sample with our key means
// another spgd (or anything else) writes as this gripper. Who yields: the newer writer, told by
// its lower sequence number; two writers started within `margin` samples of each other decide by
// writer GUID (the higher yields), so that both sides reach the same verdict. Before going silent
// the yielding side waits until the other participant reads its state, so that the other side
// sees the conflict too (and reports it), then a few periods more for best-effort losses.
#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "spg/dds/entity.hpp"
#include "spg/telemetry/telemetry.hpp"

namespace spg::telemetry {

class DuplicateGuard {
 public:
  /// A reader of `state_topic` on `participant` (ignore-local: participant). False, *error.
  bool create(dds_entity_t participant, dds_entity_t state_topic, dds_entity_t own_writer,
              std::string gripper_id, uint64_t margin, std::string* error);

  /// Once per state period, on the state thread, before publishing: takes what arrived (never
  /// blocks). `own_sequence`: our latest sample. A report when a conflict is first seen by the
  /// side that keeps publishing, or when this side commits to yield.
  std::optional<DuplicateReport> step(uint64_t own_sequence);

  bool active() const noexcept { return reader_.valid(); }   ///< create() succeeded
  bool yielded() const noexcept { return yielded_.load(); }  ///< thread-safe
  uint64_t foreign_samples() const noexcept { return foreign_.load(); }
  std::string writer() const;  ///< GUID (hex) of the last foreign writer of our key; "" if none

 private:
  struct Finding {
    bool seen = false, yield = false;
    std::string writer;
    dds_guid_t participant{};
    uint64_t sequence = 0, samples = 0;
  };
  Finding poll(uint64_t own_sequence);
  bool peer_reads(const dds_guid_t& participant) const;

  static constexpr int kYieldPeriods = 3;        // samples still sent once the peer reads us
  static constexpr int kYieldWaitPeriods = 500;  // bound on waiting for the peer to read us
  spg::dds::DdsEntity reader_;
  dds_entity_t own_writer_ = 0;
  dds_guid_t own_{};
  std::string gripper_id_;
  uint64_t margin_ = 0;
  int countdown_ = -1, waited_ = 0;  // the yield in progress (countdown_ < 0: none)
  dds_guid_t peer_{};
  Finding last_;
  std::atomic<bool> yielded_{false};
  std::atomic<uint64_t> foreign_{0};
  mutable std::mutex mutex_;  // guards writer_
  std::string writer_;
};

/// 32 hex digits of a GUID.
std::string guid_hex(const dds_guid_t& guid);

}  // namespace spg::telemetry
