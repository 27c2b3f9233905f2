#pragma once
// Private to spg_storage: the write-behind queue of operation-log rows of calls that change no
// state (dry-run plans). Bounded; the storage's writer thread takes its rows in batches, and every
// read of the operation log takes what is left first (docs/daemon.md, "Operation log").
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace spg::storage {

/// One complete row of the operations table.
struct QueuedOperation {
  std::int64_t row = 0;
  std::string name;
  std::int64_t start_ms = 0;
  std::int64_t end_ms = 0;
  std::string status_code, reason, message, result_id;
};

class OperationQueue {
 public:
  /// capacity >= 1 rows; the writer is woken early once half of it is used.
  explicit OperationQueue(std::size_t capacity);

  /// Queues the row; with the queue full, hands it back for the caller to write itself.
  std::optional<QueuedOperation> push(QueuedOperation row);
  /// Every queued row, oldest first; the queue is empty after.
  std::vector<QueuedOperation> take();
  /// For the writer thread: blocks until a row is queued, then lets more gather for up to
  /// `gather` (less once half the capacity is used or on stop). false once stopped and empty.
  bool wait_for_rows(std::chrono::milliseconds gather);
  /// Wakes the writer; wait_for_rows returns false from then on once the queue is empty.
  void stop();

 private:
  const std::size_t capacity_;
  const std::size_t early_;  ///< rows that wake the writer before `gather` has passed
  std::mutex mutex_;
  std::condition_variable rows_;
  std::vector<QueuedOperation> queue_;
  bool stopped_ = false;
};

}  // namespace spg::storage
