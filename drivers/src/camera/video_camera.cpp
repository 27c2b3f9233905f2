// VideoCameraDevice: cv::VideoCapture on V4L2 devices, video files and image sequences, one code
// path (spg/drivers/camera.hpp), through the module libspg_videoio (camera/video_source.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/videoio.hpp>  // the constants only: libspg_videoio links the library
#include <utility>

#include "../file_util.hpp"
#include "camera/capture_source.hpp"
#include "spg/core/error.hpp"
#include "spg/drivers/camera.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::drivers {

namespace {

constexpr std::size_t kMaxCalibrationBytes = 1 << 20;

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_device(const std::string& name) { return all_digits(name) || name.rfind("/dev/", 0) == 0; }

/// A network stream: "http://...", "rtsp://..." (read by FFmpeg like an IP camera).
bool is_network(const std::string& name) { return name.find("://") != std::string::npos; }

bool is_pattern(const std::string& name) {
  return !is_network(name) && name.find('%') != std::string::npos;
}

int api_of(const std::string& backend, const std::string& name) {
  if (backend == "v4l2") return cv::CAP_V4L2;
  if (backend == "ffmpeg") return cv::CAP_FFMPEG;
  if (backend == "gstreamer") return cv::CAP_GSTREAMER;
  if (backend == "images") return cv::CAP_IMAGES;
  if (backend == "mjpeg") return cv::CAP_OPENCV_MJPEG;
  if (is_device(name)) return cv::CAP_V4L2;
  if (is_network(name)) {
    return cv::CAP_FFMPEG;
  }
  return is_pattern(name) ? cv::CAP_IMAGES : cv::CAP_ANY;
}

/// cv::VideoWriter::fourcc: the four characters, first in the lowest byte (fourcc_text's inverse).
double fourcc(const std::string& f) {
  unsigned v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(f[static_cast<size_t>(i)]);
  return static_cast<double>(v);
}

std::string fourcc_text(double code) {
  const auto v = static_cast<unsigned>(code);
  std::string s;
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}

std::int64_t steady_ns() {
  using namespace std::chrono;
  return duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count();
}

vision::StereoCalibration load_calibration(const CameraConfig& c) {
  const std::string key = "camera.calibration";
  std::string text;
  if (!read_text_file(c.calibration_file, text))
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameter '" + key + "': cannot read '" + c.calibration_file + "'");
  if (text.size() > kMaxCalibrationBytes)
    throw InvalidArgument("INVALID_PARAMETER", "parameter '" + key + "': '" + c.calibration_file +
                                                   "' is larger than 1 MiB");
  vision::StereoCalibration cal;
  try {
    cal = vision::calibration_from_string(text);
  } catch (const Error& e) {
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameter '" + key + "': '" + c.calibration_file + "': " + e.what());
  }
  if (cal.image_width != c.view_width() || cal.image_height != c.height)
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameter '" + key + "': '" + c.calibration_file + "' is for " +
                              std::to_string(cal.image_width) + "x" +
                              std::to_string(cal.image_height) + " views, the camera gives " +
                              std::to_string(c.view_width()) + "x" + std::to_string(c.height));
  return cal;
}

}  // namespace

struct VideoCameraDevice::Source : camera_detail::CaptureSource {
  using CaptureSource::CaptureSource;
};

VideoCameraDevice::VideoCameraDevice(CameraConfig config, std::function<std::int64_t()> clock)
    : config_(std::move(config)),
      clock_(clock ? std::move(clock) : std::function<std::int64_t()>(steady_ns)) {
  if (!config_.calibration_file.empty()) calibration_ = load_calibration(config_);
}

VideoCameraDevice::~VideoCameraDevice() { close(); }

bool VideoCameraDevice::is_open() const { return first_ != nullptr; }

void VideoCameraDevice::close() {
  first_.reset();
  second_.reset();
}

Status VideoCameraDevice::open_source(Source& s, const std::string& name) {
  const int api = api_of(config_.backend, name);
  const auto failed = [&](const std::string& why) {
    return Status::failure("CAMERA_OPEN_FAILED", "camera source '" + name + "': " + why);
  };
  std::error_code ec;
  if (!all_digits(name) && !is_pattern(name) && !is_network(name) &&
      !std::filesystem::exists(name, ec)) {
    return failed(s.device() ? "no such device (v4l2-ctl --list-devices lists the cameras)"
                             : "no such file");
  }
  camera_detail::VideoSource& cap = s.cap();
  bool opened = false;
  try {
    if (all_digits(name)) {
      opened = cap.open_index(std::stoi(name), api);
    } else if (s.network() && (api == cv::CAP_FFMPEG || api == cv::CAP_ANY)) {
      // FFmpeg gives up on a stream that does not answer within these (else 30 s each).
      opened =
          cap.open(name, api,
                   {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, static_cast<int>(config_.open_timeout_ms),
                    cv::CAP_PROP_READ_TIMEOUT_MSEC, static_cast<int>(config_.frame_timeout_ms)});
    } else {
      opened = cap.open(name, api, {});
    }
  } catch (const cv::Exception& e) {
    return failed(std::string("OpenCV: ") + e.what());
  }
  if (!opened || !cap.is_opened()) {
    return failed(s.network() ? "cannot be opened (no answer, not a video stream, or no backend "
                                "reads it)"
                              : "cannot be opened (no backend reads it)");
  }
  if (s.device()) {
    const std::string& f = config_.fourcc;
    cap.set(cv::CAP_PROP_FOURCC, fourcc(f));
    cap.set(cv::CAP_PROP_FRAME_WIDTH, config_.width);
    cap.set(cv::CAP_PROP_FRAME_HEIGHT, config_.height);
    if (!cap.set(cv::CAP_PROP_FPS, config_.fps)) notes_.push_back(name + ": fps refused");
    cap.set(cv::CAP_PROP_BUFFERSIZE, 1);  // the newest frame, at most one old
    if (config_.exposure) {
      cap.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);  // V4L2: manual
      if (!cap.set(cv::CAP_PROP_EXPOSURE, *config_.exposure))
        notes_.push_back(name + ": exposure refused");
    }
    if (config_.gain && !cap.set(cv::CAP_PROP_GAIN, *config_.gain))
      notes_.push_back(name + ": gain refused");
    const std::string got = fourcc_text(cap.get(cv::CAP_PROP_FOURCC));
    if (got != f) notes_.push_back(name + ": pixel format " + got + ", not " + f);
    const double fps = cap.get(cv::CAP_PROP_FPS);
    if (fps > 0 && std::abs(fps - config_.fps) > 0.5)
      notes_.push_back(name + ": " + format_double(fps, 4) + " fps");
  }
  const int w = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  const int h = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (w > 0 && h > 0 && (w != config_.width || h != config_.height))
    return failed("gives " + std::to_string(w) + "x" + std::to_string(h) + " frames, configured " +
                  std::to_string(config_.width) + "x" + std::to_string(config_.height) +
                  " (camera.width, camera.height)");
  return Status::success();
}

Status VideoCameraDevice::open() {
  close();
  notes_.clear();
  frames_ = 0;
  std::string why;
  const auto make = [&why](const std::string& name) -> std::unique_ptr<Source> {
    auto video = camera_detail::make_video_source(&why);
    if (!video) return nullptr;
    return std::make_unique<Source>(std::move(video), name, is_device(name), is_network(name));
  };
  auto first = make(config_.device);
  if (!first) return Status::failure("CAMERA_OPEN_FAILED", why);
  if (Status s = open_source(*first, config_.device); !s.ok) return s;
  std::unique_ptr<Source> second;
  if (config_.layout == CameraLayout::kTwoDevices) {
    second = make(config_.device2);
    if (!second) return Status::failure("CAMERA_OPEN_FAILED", why);
    if (Status s = open_source(*second, config_.device2); !s.ok) return s;
  }
  first_ = std::move(first);
  second_ = std::move(second);
  for (Source* src : {first_.get(), second_.get()}) {
    if (src) {
      src->start(clock_);  // live sources only
    }
  }
  return Status::success();
}

Status VideoCameraDevice::lost(const std::string& detail) {
  close();
  return Status::failure("CAMERA_LOST", detail);
}

namespace {

/// Why a read of this source failed: the end of a file, or the device.
std::string read_failure(camera_detail::VideoSource& cap, const std::string& name, bool device,
                         long frames) {
  const std::string after = " after " + std::to_string(frames) + " frames";
  if (device) return "read failed on '" + name + "'" + after + " (device gone or not streaming)";
  const double count = cap.get(cv::CAP_PROP_FRAME_COUNT);
  if (count > 0 && static_cast<double>(frames) >= count)
    return "end of the video '" + name + "'" + after;
  return "no frame from '" + name + "'" + after + " (end of the sequence or a read error)";
}

}  // namespace

std::string VideoCameraDevice::read_live(std::int64_t t0, cv::Mat& a, cv::Mat& b,
                                         std::int64_t& t1) {
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::microseconds(static_cast<std::int64_t>(config_.frame_timeout_ms * 1000.0));
  t1 = 0;
  for (auto [src, out] : {std::pair{first_.get(), &a}, std::pair{second_.get(), &b}}) {
    if (!src) {
      continue;
    }
    std::int64_t stamp = 0;
    if (src->live()) {
      const camera_detail::CaptureSource::Fresh fresh = src->wait_fresh(t0, deadline);
      if (!fresh.ok) {
        return fresh.error.empty() ? "no frame from '" + src->name() + "' within " +
                                         format_double(config_.frame_timeout_ms) + " ms"
                                   : fresh.error;
      }
      if (!src->retrieve_newest(*out, deadline, stamp)) {
        return "no decodable frame from '" + src->name() + "' within " +
               format_double(config_.frame_timeout_ms) + " ms";
      }
    } else {
      if (!src->cap().grab() || !src->cap().retrieve(*out) || out->empty()) {
        return read_failure(src->cap(), src->name(), src->device(), frames_);
      }
      stamp = clock_();
    }
    t1 = std::max(t1, stamp);
  }
  return "";
}

Result<Frame> VideoCameraDevice::grab() {
  if (!is_open())
    return Result<Frame>::failure(
        Status::failure("CAMERA_LOST", "the camera is not open (" + config_.device + ")"));
  const std::int64_t t0 = clock_();
  cv::Mat a, b;
  std::int64_t t1 = 0;
  if (first_->live() || (second_ && second_->live())) {
    if (std::string why = read_live(t0, a, b, t1); !why.empty()) {
      return Result<Frame>::failure(lost(why));
    }
  } else {
    camera_detail::VideoSource& c1 = first_->cap();
    const bool got1 = c1.grab();
    const bool got2 = !second_ || second_->cap().grab();
    const bool ok1 = got1 && c1.retrieve(a) && !a.empty();
    const bool ok2 = !second_ || (got2 && second_->cap().retrieve(b) && !b.empty());
    if (!ok1 || !ok2) {
      Source& s = !ok1 ? *first_ : *second_;
      return Result<Frame>::failure(lost(read_failure(s.cap(), s.name(), s.device(), frames_)));
    }
    t1 = clock_();
    const double took_ms = static_cast<double>(t1 - t0) / 1e6;
    if (took_ms > config_.frame_timeout_ms)
      return Result<Frame>::failure(lost("no frame from '" + config_.device + "' within " +
                                         format_double(config_.frame_timeout_ms) + " ms (took " +
                                         format_double(took_ms, 5) + " ms)"));
  }
  for (const cv::Mat* m : {&a, &b}) {
    if (m->empty()) continue;
    if (m->cols != config_.width || m->rows != config_.height || m->depth() != CV_8U)
      return Result<Frame>::failure(lost("frame " + std::to_string(m->cols) + "x" +
                                         std::to_string(m->rows) + " from '" + config_.device +
                                         "', configured " + std::to_string(config_.width) + "x" +
                                         std::to_string(config_.height) + " 8-bit"));
  }
  Frame f;
  vision::StereoImages images;
  if (second_) {
    images.cam1 = a;
    images.cam2 = b;
  } else {
    const int half = config_.width / 2;
    cv::Mat left = a.colRange(0, half).clone(), right = a.colRange(half, a.cols).clone();
    images.cam1 = config_.swap_views ? right : left;
    images.cam2 = config_.swap_views ? left : right;
  }
  f.images = std::move(images);
  f.stamp_ns = std::max<std::int64_t>(t1, last_stamp_ns_ + 1);
  last_stamp_ns_ = f.stamp_ns;
  ++frames_;
  return Result<Frame>::success(std::move(f));
}

std::string VideoCameraDevice::describe() const {
  const std::string& d = config_.device;
  std::string s = is_device(d)    ? "uvc "
                  : is_network(d) ? "network "
                  : is_pattern(d) ? "images "
                                  : "video ";
  s += d;
  if (config_.layout == CameraLayout::kTwoDevices) s += " + " + config_.device2;
  s += " " + std::to_string(config_.width) + "x" + std::to_string(config_.height);
  s += config_.layout == CameraLayout::kSideBySide ? " side-by-side" : " each";
  if (is_device(d)) s += " " + config_.fourcc + " " + format_double(config_.fps, 4) + " fps";
  for (const auto& n : notes_) s += "; " + n;
  return s;
}

}  // namespace spg::drivers
