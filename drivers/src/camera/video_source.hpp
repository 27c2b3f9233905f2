#pragma once
// Private to the camera device: the cv::VideoCapture calls it makes, behind an interface, so
// that libopencv_videoio is loaded only by a process that opens a camera. videoio brings FFmpeg,
// GStreamer and OpenCV's image codecs (about 220 shared libraries) that the dynamic loader would
// otherwise resolve at every start of spgd, whatever its driver. The module libspg_videoio
// (video_module.cpp, linked with videoio) implements it; make_video_source() loads it (dlopen)
// when the first source is made, and keeps it loaded.
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace spg::drivers::camera_detail {

/// One cv::VideoCapture: each call is the cv::VideoCapture call of the same name, and a
/// cv::Exception it throws is passed on.
class VideoSource {
 public:
  VideoSource() = default;
  virtual ~VideoSource() = default;
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;

  virtual bool open_index(int index, int api) = 0;
  virtual bool open(const std::string& name, int api, const std::vector<int>& params) = 0;
  virtual bool is_opened() const = 0;
  virtual bool grab() = 0;
  virtual bool retrieve(cv::Mat& out) = 0;
  virtual bool set(int property, double value) = 0;
  virtual double get(int property) const = 0;
};

/// The module's interface version: the loader refuses a module built with another one.
constexpr int kVideoSourceAbi = 1;

/// A new, unopened source from the module. Null when the module cannot be loaded, with why in
/// *error (the module's path, dlerror()). Where the module is looked for: the environment
/// variable SPG_VIDEOIO_MODULE (a path), then the install layout beside the running program
/// (<bin>/../<libdir>/spg/modules/libspg_videoio.so), then the build tree it was built in.
std::unique_ptr<VideoSource> make_video_source(std::string* error);

}  // namespace spg::drivers::camera_detail

/// The module's entry points (C linkage, looked up by name).
extern "C" {
int spg_videoio_abi();
spg::drivers::camera_detail::VideoSource* spg_videoio_new_source();
}
