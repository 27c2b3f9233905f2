#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "file_util.hpp"
#include "spg/core/error.hpp"
#include "spg/drivers/image_codecs.hpp"
#include "spg/drivers/replay.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::drivers {

namespace fs = std::filesystem;

std::vector<std::string> ReplayConfig::keys() {
  return {"recording", "calibration_file", "object_width_mm"};
}

ReplayConfig ReplayConfig::from_params(const DriverParams& params) {
  params.check_known("replay", keys());
  ReplayConfig c;
  c.recording = params.require_string("recording");
  c.calibration_file = params.require_string("calibration_file");
  c.object_width_mm = params.get_double("object_width_mm", kNaN, 0.1, 500.0);
  return c;
}

namespace {

/// Reads at most 1 MiB + 1 byte: the recording and the calibration parsers refuse more, and a
/// path to an endless file (/dev/zero) must not exhaust memory first.
bool read_bounded(const std::string& path, std::string& out) {
  constexpr std::size_t kMax = (1 << 20) + 1;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return false;
  }
  out.assign(kMax, '\0');
  in.read(out.data(), static_cast<std::streamsize>(kMax));
  out.resize(static_cast<std::size_t>(in.gcount()));
  return true;
}

std::vector<ReplayStep> scan_image_folder(const std::string& folder) {
  // <pressure>kpa.png (side by side) or <pressure>kpa_cam1.png + <pressure>kpa_cam2.png
  static const std::regex pattern(R"(^(-?[0-9]+(?:\.[0-9]+)?)kpa(_cam([12]))?\.png$)",
                                  std::regex::icase);
  std::vector<ReplayStep> steps;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!std::regex_match(name, m, pattern)) {
      continue;
    }
    const double p = std::stod(m[1].str());
    auto it = std::find_if(steps.begin(), steps.end(), [&](const ReplayStep& s) {
      return std::abs(s.pressure_kpa - p) < 0.05;
    });
    if (it == steps.end()) {
      steps.push_back({});
      it = steps.end() - 1;
      it->pressure_kpa = p;
    }
    if (m[3].matched && m[3].str() == "2") {
      it->cam2_path = entry.path().string();
    } else {
      if (!it->cam1_path.empty()) {
        throw InvalidArgument("BAD_RECORDING",
                              "two images for " + format_double(p) + " kPa in " + folder);
      }
      it->cam1_path = entry.path().string();
    }
  }
  for (const auto& s : steps) {
    if (s.cam1_path.empty()) {
      throw InvalidArgument(
          "BAD_RECORDING",
          "no first-camera image for " + format_double(s.pressure_kpa) + " kPa in " + folder);
    }
  }
  if (steps.empty()) {
    throw InvalidArgument("BAD_RECORDING", "no <pressure>kpa[_cam1|_cam2].png image in " + folder);
  }
  std::sort(steps.begin(), steps.end(), [](const ReplayStep& a, const ReplayStep& b) {
    return a.pressure_kpa < b.pressure_kpa;
  });
  return steps;
}

}  // namespace

ReplayDriver::ReplayDriver(ReplayConfig config) : config_(std::move(config)) {
  std::error_code ec;
  if (!fs::exists(config_.recording, ec)) {
    throw InvalidArgument("RECORDING_NOT_FOUND",
                          "replay recording " + config_.recording + " does not exist");
  }
  if (fs::is_directory(config_.recording, ec)) {
    images_ = true;
    steps_ = scan_image_folder(config_.recording);
  } else {
    std::string text;
    if (!read_bounded(config_.recording, text)) {
      throw InvalidArgument("RECORDING_NOT_FOUND", "cannot read " + config_.recording);
    }
    steps_ = parse_replay_csv(text);
    std::sort(steps_.begin(), steps_.end(), [](const ReplayStep& a, const ReplayStep& b) {
      return a.pressure_kpa < b.pressure_kpa;
    });
  }
  std::string text;
  if (!read_bounded(config_.calibration_file, text)) {
    throw InvalidArgument("CALIBRATION_FILE_UNREADABLE",
                          "cannot read calibration file " + config_.calibration_file);
  }
  calibration_ = vision::calibration_from_string(text);
  min_kpa_ = std::min(0.0, steps_.front().pressure_kpa);
  max_kpa_ = std::max(0.0, steps_.back().pressure_kpa);
}

Capabilities ReplayDriver::capabilities() const {
  Capabilities caps;
  caps.min_pressure_kpa = min_kpa_;
  caps.max_pressure_kpa = max_kpa_;
  caps.pressure_resolution_kpa = 0.05;
  caps.has_camera = true;
  caps.camera_gives_images = images_;
  caps.description = "replay of " + config_.recording + " (" + std::to_string(steps_.size()) +
                     " steps" + (images_ ? ", images)" : ", observations)");
  return caps;
}

std::optional<vision::StereoCalibration> ReplayDriver::calibration() const { return calibration_; }

Status ReplayDriver::do_configure() {
  std::error_code ec;
  if (!fs::exists(config_.recording, ec)) {
    return Status::failure("RECORDING_NOT_FOUND", config_.recording + " went away");
  }
  current_ = -1;
  return Status::success();
}

Status ReplayDriver::do_activate() { return do_vent(); }

Status ReplayDriver::do_deactivate() { return Status::success(); }

Status ReplayDriver::do_set_pressure_kpa(double p) {
  for (size_t i = 0; i < steps_.size(); ++i) {
    if (std::abs(steps_[i].pressure_kpa - p) < 0.05) {
      current_ = static_cast<int>(i);
      return Status::success();
    }
  }
  std::string recorded;
  for (const auto& s : steps_) {
    recorded += (recorded.empty() ? "" : ", ") + format_double(s.pressure_kpa);
  }
  return Status::failure(
      "PRESSURE_NOT_RECORDED",
      "pressure " + format_double(p) + " kPa was not recorded; recorded: " + recorded + " kPa");
}

Result<double> ReplayDriver::do_read_pressure_kpa() {
  return Result<double>::success(current_ >= 0 ? steps_[current_].pressure_kpa : 0.0);
}

Status ReplayDriver::do_vent() {
  current_ = -1;
  for (size_t i = 0; i < steps_.size(); ++i) {
    if (std::abs(steps_[i].pressure_kpa) < 0.05) {
      current_ = static_cast<int>(i);
    }
  }
  return Status::success();
}

Result<Frame> ReplayDriver::do_capture() {
  if (current_ < 0) {
    return Result<Frame>::failure(
        Status::failure("PRESSURE_NOT_RECORDED", "no step recorded at 0 kPa"));
  }
  const ReplayStep& step = steps_[current_];
  Frame frame;
  frame.stamp_ns = now_ns();
  frame.pressure_kpa = step.pressure_kpa;
  if (!images_) {
    frame.observation = step.observation;
    return Result<Frame>::success(std::move(frame));
  }
  std::string error;
  cv::Mat a = read_colour_image(step.cam1_path, &error);
  if (a.empty()) {
    return Result<Frame>::failure(fail("RECORDING_UNREADABLE", error));
  }
  vision::StereoImages images;
  if (step.cam2_path.empty()) {
    const int half = a.cols / 2;
    images.cam1 = a(cv::Rect(0, 0, half, a.rows)).clone();
    images.cam2 = a(cv::Rect(half, 0, half, a.rows)).clone();
  } else {
    images.cam1 = a;
    images.cam2 = read_colour_image(step.cam2_path, &error);
    if (images.cam2.empty()) {
      return Result<Frame>::failure(fail("RECORDING_UNREADABLE", error));
    }
  }
  frame.images = std::move(images);
  return Result<Frame>::success(std::move(frame));
}

}  // namespace spg::drivers
