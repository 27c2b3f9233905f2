// CalibrateCamera's request and response converters (requests.hpp).
#include "spg/api/requests.hpp"
#include "spg/core/error.hpp"
#include "spg/wire/convert_camera.hpp"

namespace spg::api {

domain::CalibrateCameraCommand to_command(const v1::CalibrateCameraRequest& r) {
  domain::CalibrateCameraCommand c;
  switch (r.source_case()) {
    case v1::CalibrateCameraRequest::kImages: {
      const auto& pairs = r.images().pairs();
      if (static_cast<std::size_t>(pairs.size()) > kMaxImagePairs)
        throw InvalidField("images", "TOO_MANY_VIEWS",
                           "at most " + std::to_string(kMaxImagePairs) + " image pairs");
      domain::CalibrationImages images;
      for (int i = 0; i < pairs.size(); ++i) {
        const auto& p = pairs[i];
        if (p.cam1().empty())
          throw InvalidField("images", "IMAGE_UNREADABLE",
                             "pair " + std::to_string(i) + " has no camera 1 image");
        images.pairs.push_back({p.cam1(), p.cam2(), bounded("images.name", p.name())});
      }
      c.source = std::move(images);
      break;
    }
    case v1::CalibrateCameraRequest::kCapture:
      c.source = domain::CameraCaptureViews{r.capture().views(), r.capture().interval_ms()};
      break;
    default:
      throw InvalidField("source", "MISSING_SOURCE", "set images or capture");
  }
  if (!r.has_board())
    throw InvalidField("board", "BOARD_INVALID",
                       "the chessboard (inner corners, square) is required");
  const auto clamp = [](std::uint32_t v) {
    return static_cast<int>(std::min<std::uint32_t>(v, 1000));
  };
  c.board = {clamp(r.board().inner_cols()), clamp(r.board().inner_rows()), r.board().square_mm()};
  c.name = bounded("name", r.name());
  if (r.max_rms_px() != 0.0) c.max_rms_px = r.max_rms_px();
  if (r.min_views() != 0) c.min_views = r.min_views();
  c.skip_views_without_board = r.skip_views_without_board();
  return c;
}

v1::CalibrateCameraResponse to_response(const domain::CalibrateCameraOutcome& o) {
  v1::CalibrateCameraResponse r;
  *r.mutable_calibration() = wire::to_proto(o.calibration);
  r.set_operation_id(o.operation_id);
  return r;
}

}  // namespace spg::api
