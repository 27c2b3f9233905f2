#include "operation_queue.hpp"

#include <algorithm>
#include <utility>

namespace spg::storage {

OperationQueue::OperationQueue(std::size_t capacity)
    : capacity_(std::max<std::size_t>(1, capacity)),
      early_(std::max<std::size_t>(1, capacity_ / 2)) {}

std::optional<QueuedOperation> OperationQueue::push(QueuedOperation row) {
  std::size_t size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= capacity_) return row;
    queue_.push_back(std::move(row));
    size = queue_.size();
  }
  // The writer waits for the first row, then for `early_` rows (or its gathering time).
  if (size == 1 || size == early_) rows_.notify_one();
  return std::nullopt;
}

std::vector<QueuedOperation> OperationQueue::take() {
  std::vector<QueuedOperation> out;
  std::lock_guard<std::mutex> lock(mutex_);
  out.swap(queue_);
  return out;
}

bool OperationQueue::wait_for_rows(std::chrono::milliseconds gather) {
  std::unique_lock<std::mutex> lock(mutex_);
  rows_.wait(lock, [&] { return stopped_ || !queue_.empty(); });
  if (queue_.empty()) return false;  // stopped
  rows_.wait_for(lock, gather, [&] { return stopped_ || queue_.size() >= early_; });
  return true;
}

void OperationQueue::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  rows_.notify_all();
}

}  // namespace spg::storage
