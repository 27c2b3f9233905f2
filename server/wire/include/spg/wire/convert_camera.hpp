#pragma once
// Conversions of the camera calibration records (spg/domain/camera.hpp) <-> spg.v1 messages.
#include "spg/domain/camera.hpp"
#include "spg/v1/camera.pb.h"

namespace spg::wire {

/// Every field, id and times included.
v1::CameraCalibration to_proto(const domain::StoredCalibration& calibration);
/// Throws Error("STORAGE_CORRUPT") when the matrices do not have their sizes.
domain::StoredCalibration stored_calibration_from_proto(const v1::CameraCalibration& calibration);
v1::ChessboardSpec to_proto(const domain::ChessboardSpec& board);

}  // namespace spg::wire
