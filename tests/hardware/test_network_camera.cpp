// The camera device on a network stream (an MJPEG-over-HTTP camera served in process by the
// tests' MjpegServer, read by OpenCV's FFmpeg backend): frames arrive, a grab never returns a
// frame that waited in a buffer while the scene changed, a camera that stops delivering or goes
// away is CAMERA_LOST, and open() reconnects once it is back.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "mjpeg_server.hpp"
#include "spg/drivers/camera.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using drivers::CameraConfig;
using drivers::VideoCameraDevice;

constexpr int kWidth = 320, kHeight = 120;

/// Frame k is uniformly grey at 4 k (mod 256): JPEG keeps a flat grey within a level or two.
std::vector<unsigned char> numbered_frame(int k) {
  cv::Mat m(kHeight, kWidth, CV_8UC3, cv::Scalar::all((4 * k) % 256));
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", m, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  return jpeg;
}

int number_of(const cv::Mat& view) {
  return static_cast<int>(std::lround(cv::mean(view)[0] / 4.0));
}

/// Publishes numbered frames every 20 ms from its own thread (frames 1, 2, ...; 63 at most, so
/// that the grey level does not wrap).
class Publisher {
 public:
  explicit Publisher(MjpegServer& server) : server_(server) {
    thread_ = std::thread([this] {
      while (!stop_ && count_ < 63) {
        server_.publish(numbered_frame(count_ + 1));
        ++count_;
        std::this_thread::sleep_for(20ms);
      }
    });
  }
  ~Publisher() {
    stop_ = true;
    thread_.join();
  }
  int published() const { return count_.load(); }

 private:
  MjpegServer& server_;
  std::atomic<bool> stop_{false};
  std::atomic<int> count_{0};
  std::thread thread_;
};

CameraConfig network_config(int port, double frame_timeout_ms = 1000.0) {
  CameraConfig c;
  c.device = "http://127.0.0.1:" + std::to_string(port) + "/stream.mjpg";
  c.width = kWidth;
  c.height = kHeight;
  c.frame_timeout_ms = frame_timeout_ms;
  c.open_timeout_ms = 3000.0;
  return c;
}

TEST(NetworkCamera, AGrabIsNeverAFrameThatWaitedInABuffer) {
  MjpegServer server(0);
  Publisher pub(server);
  VideoCameraDevice cam(network_config(server.port()));
  ASSERT_TRUE(cam.open().ok);
  EXPECT_NE(cam.describe().find("network http://127.0.0.1:"), std::string::npos) << cam.describe();
  auto first = cam.grab();
  ASSERT_TRUE(first.ok()) << first.status.detail;
  ASSERT_TRUE(first.value.images);
  EXPECT_EQ(first.value.images->cam1.cols, kWidth / 2);
  // Nobody grabs for 0.6 s while the publisher goes on (30 frames): a frame read on demand now
  // would be one that waited in the socket and FFmpeg's buffers since the last read.
  std::this_thread::sleep_for(600ms);
  for (int i = 0; i < 3; ++i) {
    const int before = pub.published();  // published before the grab was asked for
    auto f = cam.grab();
    ASSERT_TRUE(f.ok()) << f.status.reason << ": " << f.status.detail;
    const int got = number_of(f.value.images->cam1);
    EXPECT_GE(got, before) << "grab " << i << " returned frame " << got << ", but frame " << before
                           << " had been published before it was asked for";
    EXPECT_GT(f.value.stamp_ns, first.value.stamp_ns);
    std::this_thread::sleep_for(200ms);
  }
}

TEST(NetworkCamera, AStreamThatStopsDeliveringIsCameraLostThenReopens) {
  MjpegServer server(0);
  Publisher pub(server);
  VideoCameraDevice cam(network_config(server.port(), 1000.0));
  ASSERT_TRUE(cam.open().ok);
  ASSERT_TRUE(cam.grab().ok());
  server.set_paused(true);  // connected, but no frame comes (one may still be on its way)
  drivers::Result<drivers::Frame> lost = cam.grab();
  for (int i = 0; i < 3 && lost.ok(); ++i) {
    lost = cam.grab();
  }
  ASSERT_FALSE(lost.ok()) << "frames keep coming from a paused stream";
  EXPECT_EQ(lost.status.reason, "CAMERA_LOST");
  // Either the grab's own wait or FFmpeg's read timeout (both 1000 ms) ends it: the source named.
  EXPECT_NE(lost.status.detail.find("stream.mjpg"), std::string::npos) << lost.status.detail;
  EXPECT_FALSE(cam.is_open());
  server.set_paused(false);
  ASSERT_TRUE(cam.open().ok);
  auto again = cam.grab();
  EXPECT_TRUE(again.ok()) << again.status.detail;
}

TEST(NetworkCamera, ACameraThatGoesAwayIsLostAndUnreachableUntilItIsBack) {
  auto server = std::make_unique<MjpegServer>(0);
  const int port = server->port();
  VideoCameraDevice cam(network_config(port));
  {
    Publisher pub(*server);
    ASSERT_TRUE(cam.open().ok);
    ASSERT_TRUE(cam.grab().ok());
    server->stop();  // closes the connection, stops listening
    auto lost = cam.grab();
    ASSERT_FALSE(lost.ok());
    EXPECT_EQ(lost.status.reason, "CAMERA_LOST");
    EXPECT_NE(lost.status.detail.find("stream.mjpg"), std::string::npos) << lost.status.detail;
  }
  const auto refused = cam.open();
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(refused.reason, "CAMERA_OPEN_FAILED");
  EXPECT_NE(refused.detail.find(":" + std::to_string(port)), std::string::npos) << refused.detail;
  server = std::make_unique<MjpegServer>(port);  // back on the same port
  Publisher pub(*server);
  ASSERT_TRUE(cam.open().ok);
  EXPECT_TRUE(cam.grab().ok());
}

TEST(NetworkCamera, AStreamOfAnotherSizeIsRefusedAtOpen) {
  MjpegServer server(0);
  Publisher pub(server);
  CameraConfig c = network_config(server.port());
  c.width = 640;
  VideoCameraDevice cam(c);
  const auto s = cam.open();
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.reason, "CAMERA_OPEN_FAILED");
  EXPECT_NE(s.detail.find("gives 320x120 frames, configured 640x120"), std::string::npos)
      << s.detail;
}

}  // namespace
}  // namespace spg::test
