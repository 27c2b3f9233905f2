#pragma once
// Private to the camera device (video_camera.cpp): one video source (video_source.hpp).
//
// A file or an image sequence is read on demand: each grab reads its next frame. A live source
// (a V4L2 device, a network stream) is read continuously by a thread of its own, and a grab takes
// the first frame whose read ended after the grab was asked for. A live source that nobody reads
// does not stand still: a UVC driver keeps the first frames after the last read in its queued
// buffers, a network stream piles up in the socket and in FFmpeg's buffers, so an on-demand read
// after a few seconds of settling returns a frame from before the pressure changed. Read
// continuously, the buffers stay empty and the frame is at most about one frame period (plus the
// transport's latency) older than the request.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "camera/video_source.hpp"

namespace spg::drivers::camera_detail {

using Clock = std::function<std::int64_t()>;
using Deadline = std::chrono::steady_clock::time_point;

class CaptureSource {
 public:
  CaptureSource(std::unique_ptr<VideoSource> source, std::string name, bool device, bool network)
      : name_(std::move(name)), device_(device), network_(network), cap_(std::move(source)) {}
  ~CaptureSource() { stop(); }
  CaptureSource(const CaptureSource&) = delete;
  CaptureSource& operator=(const CaptureSource&) = delete;

  const std::string& name() const noexcept { return name_; }
  bool device() const noexcept { return device_; }
  bool network() const noexcept { return network_; }
  bool live() const noexcept { return device_ || network_; }
  /// The capture itself: for opening and setting up, and for on-demand reads. Once start() ran,
  /// only the reader thread and retrieve_newest() touch it.
  VideoSource& cap() noexcept { return *cap_; }

  /// Starts the reader thread (live sources only). `clock` stamps the frames' arrival.
  void start(Clock clock);
  /// Stops and joins the reader (waits for its read in progress: at most a read timeout).
  void stop();

  struct Fresh {
    bool ok = false;
    std::int64_t stamp_ns = 0;  ///< when the frame's read ended (clock)
    std::string error;          ///< the reader's failure, empty on a timeout
  };
  /// Waits until a frame's read ended after `after_ns`, the reader failed, or `deadline`.
  Fresh wait_fresh(std::int64_t after_ns, Deadline deadline);
  /// Decodes the newest grabbed frame into `out` (the reader waits meanwhile) and gives its
  /// arrival stamp (it may be newer than wait_fresh's). False when the capture could not be had
  /// before `deadline` or the decode failed.
  bool retrieve_newest(cv::Mat& out, Deadline deadline, std::int64_t& stamp_ns);
  /// Frames the reader has grabbed since start().
  long grabbed() const;

 private:
  void read_loop(const Clock& clock);

  std::string name_;
  bool device_ = false;
  bool network_ = false;
  std::unique_ptr<VideoSource> cap_;  ///< never null
  std::timed_mutex cap_m_;            ///< guards cap_ and cap_stamp_ns_ once the reader runs
  std::int64_t cap_stamp_ns_ = 0;     ///< arrival of the frame cap_ holds
  std::thread reader_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex m_;  ///< the fields below
  std::condition_variable cv_;
  bool retrieving_ = false;  ///< a retrieve waits for the capture: the reader lets it in
  std::int64_t stamp_ns_ = 0;
  long grabbed_ = 0;
  std::string error_;
};

}  // namespace spg::drivers::camera_detail
