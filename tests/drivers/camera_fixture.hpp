#pragma once
// Rendered stereo frames (drivers/sim) written as real video files and image sequences, for the
// camera device tests: MJPG AVI through cv::VideoWriter, PNG sequences through cv::imwrite.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "spg/drivers/camera.hpp"
#include "spg/sim/renderer.hpp"
#include "spg/test/temp_dir.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::test {

inline cv::Mat side_by_side(const vision::StereoImages& v) {
  cv::Mat out;
  cv::hconcat(v.cam1, v.cam2, out);
  return out;
}

/// `count` frames of the study's scene, both tips closing by 0.4 mm per frame.
inline std::vector<vision::StereoImages> rendered_frames(int count) {
  const vision::StereoCalibration cal = vision::study_calibration();
  sim::RenderOptions o;
  o.noise_sigma = 1.0;
  std::vector<vision::StereoImages> out;
  for (int k = 0; k < count; ++k)
    out.push_back(sim::render_stereo(cal, sim::study_scene(0.4 * k), o, 7 + k).images);
  return out;
}

/// Writes frames into an MJPG AVI with OpenCV's own encoder (no codec library needed).
inline void write_mjpg(const std::string& path, const std::vector<cv::Mat>& frames) {
  ASSERT_FALSE(frames.empty());
  cv::VideoWriter w(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                    frames.front().size(), {cv::VIDEOWRITER_PROP_QUALITY, 95});
  ASSERT_TRUE(w.isOpened()) << path;
  for (const auto& f : frames) w.write(f);
  w.release();
}

inline std::string write_calibration(const TempDir& dir) {
  const std::string path = (dir / "stereo.yml").string();
  std::ofstream(path) << vision::calibration_to_string(vision::study_calibration());
  return path;
}

/// Mean absolute grey-level difference over all channels.
inline double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3.0;
}

}  // namespace spg::test
