#pragma once
// The fiducial markers on the SPA tips: ArUco DICT_4X4_50, mounted on each finger next to its tip,
// facing the camera. The marker centre sits at a fixed offset from the tip point (the finger's
// inner contact point), expressed in the camera-1 frame; the pipeline subtracts it.
#include <opencv2/core.hpp>

namespace spg::vision {

struct TipMarker {
  int id = 0;
  double size_mm = 10.0;         ///< black square side (ArUco 4x4 plus a one-cell black border)
  double plate_mm = 13.0;        ///< white plate (quiet zone) around it
  cv::Vec3d offset_mm{0, 0, 0};  ///< marker centre minus tip point, camera-1 frame
};

/// Left tip: id 0, marker outward (-x) and above (-y) the tip so the tip row stays clear.
TipMarker default_left_marker();
/// Right tip: id 1, mirrored.
TipMarker default_right_marker();

}  // namespace spg::vision
