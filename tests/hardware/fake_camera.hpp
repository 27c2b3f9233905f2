#pragma once
// Test-only: a CameraDevice that hands out blank stereo pairs and can be made to lose frames.
#include <atomic>
#include <memory>

#include "spg/drivers/devices.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::test {

struct FakeCameraControl {
  std::atomic<bool> lost{false};
  std::atomic<int> opens{0};
  std::atomic<int> grabs{0};
};

class FakeCamera final : public drivers::CameraDevice {
 public:
  explicit FakeCamera(std::shared_ptr<FakeCameraControl> control) : c_(std::move(control)) {}
  drivers::Status open() override {
    ++c_->opens;
    open_ = !c_->lost;
    return open_ ? drivers::Status::success()
                 : drivers::Status::failure("CAMERA_OPEN_FAILED", "fake camera is unplugged");
  }
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  drivers::Result<drivers::Frame> grab() override {
    ++c_->grabs;
    if (c_->lost || !open_) {
      return drivers::Result<drivers::Frame>::failure(
          drivers::Status::failure("CAMERA_LOST", "fake camera: no frame within 1000 ms"));
    }
    drivers::Frame f;
    f.stamp_ns = 1;
    f.images = vision::StereoImages{cv::Mat(4, 4, CV_8UC3), cv::Mat(4, 4, CV_8UC3)};
    return drivers::Result<drivers::Frame>::success(f);
  }
  std::optional<vision::StereoCalibration> calibration() const override {
    return vision::study_calibration();
  }
  std::string describe() const override { return "fake camera"; }

 private:
  std::shared_ptr<FakeCameraControl> c_;
  bool open_ = false;
};

}  // namespace spg::test
