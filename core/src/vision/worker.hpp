#pragma once
// Internal: one thread kept for a pipeline's life, to search camera 2 while the caller searches
// camera 1 (a thread started per frame cost about 0.1 ms of CPU in bench_vision).
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace spg::vision::detail {

class Worker {
 public:
  Worker() = default;
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  ~Worker();  ///< stops and joins the thread (no job may be running)

  /// Starts *job on the thread (started on the first call); *job must live until wait()
  /// returns. False, and *job not run, when the thread is busy with another caller's job or no
  /// thread can be had.
  bool start(const std::function<void()>* job);
  /// After a start() that returned true: waits for the job, rethrows what it threw.
  void wait();

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable changed_;
  const std::function<void()>* job_ = nullptr;  ///< set by start, taken by the thread
  bool busy_ = false;                           ///< from start() to wait()
  bool done_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

/// Runs a job on a Worker while the caller does its own part: finish() waits for it (or, when
/// the worker could not take it, runs it here). The destructor waits too, so a caller that
/// throws never leaves the job running on what it unwinds.
class Handoff {
 public:
  Handoff(Worker& worker, const std::function<void()>& job)
      : worker_(worker), job_(job), started_(worker.start(&job)) {}
  Handoff(const Handoff&) = delete;
  Handoff& operator=(const Handoff&) = delete;
  ~Handoff();
  void finish();

 private:
  Worker& worker_;
  const std::function<void()>& job_;
  bool started_;
};

}  // namespace spg::vision::detail
