#include "worker.hpp"

#include <system_error>
#include <utility>

namespace spg::vision::detail {

Worker::~Worker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool Worker::start(const std::function<void()>* job) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (busy_) return false;
  if (!thread_.joinable()) {
    try {
      thread_ = std::thread(&Worker::run, this);
    } catch (const std::system_error&) {  // no thread to be had: the caller runs the job
      return false;
    }
  }
  busy_ = true;
  done_ = false;
  job_ = job;
  changed_.notify_all();
  return true;
}

void Worker::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return done_; });
  busy_ = false;
  if (std::exception_ptr e = std::exchange(error_, nullptr)) std::rethrow_exception(e);
}

void Worker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stop_ || job_ != nullptr; });
    if (stop_) return;
    const std::function<void()>* job = std::exchange(job_, nullptr);
    lock.unlock();
    std::exception_ptr error;
    try {
      (*job)();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    done_ = true;
    changed_.notify_all();
  }
}

Handoff::~Handoff() {
  if (!started_) return;
  try {
    worker_.wait();
  } catch (...) {  // unwinding already: the caller's own exception is the one reported
  }
}

void Handoff::finish() {
  if (!started_) {
    job_();
    return;
  }
  started_ = false;
  worker_.wait();
}

}  // namespace spg::vision::detail
