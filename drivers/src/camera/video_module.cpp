// libspg_videoio: the camera's cv::VideoCapture, in a module of its own (video_source.hpp).
#include <opencv2/videoio.hpp>

#include "camera/video_source.hpp"

namespace spg::drivers::camera_detail {
namespace {

class OpenCvSource final : public VideoSource {
 public:
  bool open_index(int index, int api) override { return cap_.open(index, api); }
  bool open(const std::string& name, int api, const std::vector<int>& params) override {
    return params.empty() ? cap_.open(name, api) : cap_.open(name, api, params);
  }
  bool is_opened() const override { return cap_.isOpened(); }
  bool grab() override { return cap_.grab(); }
  bool retrieve(cv::Mat& out) override { return cap_.retrieve(out); }
  bool set(int property, double value) override { return cap_.set(property, value); }
  double get(int property) const override { return cap_.get(property); }

 private:
  cv::VideoCapture cap_;
};

}  // namespace
}  // namespace spg::drivers::camera_detail

extern "C" {
__attribute__((visibility("default"))) int spg_videoio_abi() {
  return spg::drivers::camera_detail::kVideoSourceAbi;
}
__attribute__((visibility("default"))) spg::drivers::camera_detail::VideoSource*
spg_videoio_new_source() {
  return new spg::drivers::camera_detail::OpenCvSource();
}
}
