#pragma once
// Test-only: an HTTP MJPEG server on 127.0.0.1, the way an IP camera delivers frames: every
// GET is answered with `multipart/x-mixed-replace` and then one JPEG part per published frame,
// for as long as the client stays connected. A client slower than the publisher skips frames
// (it always gets the newest one), and the socket's send buffer is kept small, so a reader that
// keeps up sees frames at most about one frame old. OpenCV's FFmpeg backend reads it like any
// network camera (cv::VideoCapture("http://127.0.0.1:PORT/stream.mjpg", cv::CAP_FFMPEG)).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace spg::test {

class MjpegServer {
 public:
  /// Listens on 127.0.0.1:port (0: a free port; a fixed one is reused with SO_REUSEADDR, so a
  /// restarted peer takes its old port again). Throws std::runtime_error when it cannot.
  explicit MjpegServer(int port);
  ~MjpegServer();
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;

  int port() const noexcept { return port_; }
  /// The newest frame for every client (JPEG bytes).
  void publish(std::vector<unsigned char> jpeg);
  /// Paused: connections stay open but no frame is sent (a camera that stopped delivering).
  void set_paused(bool paused);
  /// Clients accepted so far.
  long connections() const noexcept { return connections_.load(); }
  /// Frames sent, all clients together.
  long frames_sent() const noexcept { return sent_.load(); }
  /// Closes every connection and stops listening (the destructor does it too).
  void stop();

 private:
  struct Client;
  void accept_loop();
  void serve(Client& client);

  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> paused_{false};
  std::atomic<long> connections_{0};
  std::atomic<long> sent_{0};
  std::mutex m_;
  std::condition_variable cv_;
  std::shared_ptr<const std::vector<unsigned char>> frame_;  ///< newest, under m_
  std::uint64_t seq_ = 0;                                    ///< of frame_, under m_
  std::vector<std::unique_ptr<Client>> clients_;             ///< under m_
  std::thread acceptor_;
};

}  // namespace spg::test
