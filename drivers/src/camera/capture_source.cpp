// The camera device's capture source and its continuous reader (capture_source.hpp).
#include "camera/capture_source.hpp"

namespace spg::drivers::camera_detail {

void CaptureSource::start(Clock clock) {
  if (!live() || reader_.joinable()) {
    return;
  }
  stopping_ = false;
  {
    std::lock_guard<std::mutex> lock(m_);
    stamp_ns_ = 0;
    grabbed_ = 0;
    error_.clear();
    retrieving_ = false;
  }
  reader_ = std::thread([this, c = std::move(clock)] { read_loop(c); });
}

void CaptureSource::stop() {
  stopping_ = true;
  cv_.notify_all();
  if (reader_.joinable()) {
    reader_.join();
  }
}

void CaptureSource::read_loop(const Clock& clock) {
  while (!stopping_.load()) {
    {
      // A retrieve that waits for the capture goes first (std::timed_mutex is not fair).
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait(lock, [&] { return !retrieving_ || stopping_.load(); });
    }
    if (stopping_.load()) {
      break;
    }
    bool ok = false;
    std::int64_t now = 0;
    {
      std::lock_guard<std::timed_mutex> cap_lock(cap_m_);
      ok = cap_->grab();
      now = clock();
      if (ok) {
        cap_stamp_ns_ = now;
      }
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      if (ok) {
        stamp_ns_ = now;
        ++grabbed_;
      } else {
        error_ = "read failed on '" + name_ + "' after " + std::to_string(grabbed_) + " frames (" +
                 (network_ ? "the stream ended, the connection closed or no data came within "
                             "camera.frame_timeout_ms"
                           : "device gone or not streaming") +
                 ")";
      }
    }
    cv_.notify_all();
    if (!ok) {
      break;
    }
  }
}

CaptureSource::Fresh CaptureSource::wait_fresh(std::int64_t after_ns, Deadline deadline) {
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait_until(lock, deadline, [&] { return stamp_ns_ > after_ns || !error_.empty(); });
  Fresh f;
  f.ok = stamp_ns_ > after_ns;
  f.stamp_ns = stamp_ns_;
  f.error = error_;
  return f;
}

bool CaptureSource::retrieve_newest(cv::Mat& out, Deadline deadline, std::int64_t& stamp_ns) {
  {
    std::lock_guard<std::mutex> lock(m_);
    retrieving_ = true;
  }
  bool ok = false;
  if (cap_m_.try_lock_until(deadline)) {
    ok = cap_->retrieve(out) && !out.empty();
    stamp_ns = cap_stamp_ns_;
    cap_m_.unlock();
  }
  {
    std::lock_guard<std::mutex> lock(m_);
    retrieving_ = false;
  }
  cv_.notify_all();
  return ok;
}

long CaptureSource::grabbed() const {
  std::lock_guard<std::mutex> lock(m_);
  return grabbed_;
}

}  // namespace spg::drivers::camera_detail
