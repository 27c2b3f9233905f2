#pragma once
// Value types shared by the vision pipeline, the drivers and the daemon. Camera 1 is the reference
// frame of every 3D position; lengths in mm, pixels in px.
#include <opencv2/core.hpp>
#include <string>

namespace spg::vision {

/// A stereo calibration as cv::stereoCalibrate names it (T in mm, x2 = R * x1 + T).
struct StereoCalibration {
  int image_width = 0;
  int image_height = 0;
  cv::Matx33d K1 = cv::Matx33d::eye();
  cv::Mat D1 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Matx33d K2 = cv::Matx33d::eye();
  cv::Mat D2 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T = {0.0, 0.0, 0.0};
};

struct Pixel {
  double u = 0.0;
  double v = 0.0;
};

/// One point seen by both cameras.
struct Correspondence {
  Pixel cam1;
  Pixel cam2;
};

/// Already-extracted pixel observations of one stereo frame (as the study recorded them, or as
/// the replay driver plays them). Tips are required; the object's outer edges are optional.
struct StereoObservation {
  Correspondence left_tip;
  Correspondence right_tip;
  bool has_edges = false;
  Correspondence left_edge;  ///< the object's outer edge on the left tip's side
  Correspondence right_edge;
  bool undistorted = true;  ///< pixels are in undistorted images (else undistorted first)
};

/// A raw stereo pair (8-bit, grey or BGR), one image per camera.
struct StereoImages {
  cv::Mat cam1;
  cv::Mat cam2;
};

}  // namespace spg::vision
