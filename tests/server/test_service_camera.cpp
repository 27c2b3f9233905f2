// CalibrateCamera through gRPC: rendered chessboard views of the mock's camera pair as JPEG
// pairs, the result stored, written and used by the next SenseStiffness; refusals as statuses.
#include <filesystem>

#include "service_fixture.hpp"
#include "spg/test/board_views.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::server::testing {
namespace {

class CalibrateCameraService : public ServiceTest {
 protected:
  static v1::CalibrateCameraRequest request(std::size_t views) {
    static const std::vector<vision::StereoImages> rendered =
        spg::test::board_views(vision::study_calibration());  // the mock's camera pair
    v1::CalibrateCameraRequest r;
    for (std::size_t i = 0; i < views && i < rendered.size(); ++i) {
      auto* p = r.mutable_images()->add_pairs();
      p->set_cam1(spg::test::jpeg(rendered[i].cam1));
      p->set_cam2(spg::test::jpeg(rendered[i].cam2));
      p->set_name("pair" + std::to_string(i));
    }
    r.mutable_board()->set_inner_cols(9);
    r.mutable_board()->set_inner_rows(6);
    r.mutable_board()->set_square_mm(10.0);
    r.set_name("bench camera");
    return r;
  }
  std::size_t calibration_files() const {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& f : std::filesystem::directory_iterator(dir_ / "calibrations", ec)) {
      (void)f;
      ++n;
    }
    return n;
  }
};

TEST_F(CalibrateCameraService, TwentyRenderedViewsRecoverFocalLengthAndBaseline) {
  v1::CalibrateCameraResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->CalibrateCamera(c.get(), request(20), &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const v1::CameraCalibration& cal = r.calibration();
  const vision::StereoCalibration truth = vision::study_calibration();
  std::printf(
      "[figures] CalibrateCamera over gRPC, 20 JPEG pairs: RMS %.3f px, fx1 %.2f fy1 %.2f "
      "fx2 %.2f (truth %.1f), baseline %.3f mm (truth %.1f)\n",
      cal.rms_px(), cal.k1(0), cal.k1(4), cal.k2(0), truth.K1(0, 0), cal.baseline_mm(),
      cv::norm(truth.T));
  EXPECT_NEAR(cal.k1(0), truth.K1(0, 0), 0.005 * truth.K1(0, 0));
  EXPECT_NEAR(cal.k1(4), truth.K1(1, 1), 0.005 * truth.K1(1, 1));
  EXPECT_NEAR(cal.k2(0), truth.K2(0, 0), 0.005 * truth.K2(0, 0));
  EXPECT_NEAR(cal.baseline_mm(), cv::norm(truth.T), 0.005 * cv::norm(truth.T));
  EXPECT_TRUE(cal.active());
  EXPECT_EQ(cal.name(), "bench camera");
  EXPECT_EQ(cal.views_size(), 20);
  EXPECT_EQ(read_text(cal.file_path()), cal.calibration_yaml());
  EXPECT_EQ(std::filesystem::path(cal.file_path()).parent_path(), dir_ / "calibrations");
  EXPECT_FALSE(r.operation_id().empty());
  // The vision pipeline of sensing uses it (after a restart too: it is stored).
  restart();
  sense_ok();
}

TEST_F(CalibrateCameraService, ABadViewSetIsInvalidArgumentWithItsReasonAndStoresNothing) {
  v1::CalibrateCameraResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->CalibrateCamera(c.get(), request(4), &r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const v1::ErrorDetail d = detail_of(*c);
  EXPECT_EQ(d.reason(), "TOO_FEW_VIEWS");
  EXPECT_EQ(d.field(), "images");
  EXPECT_NE(s.error_message().find("at least 10"), std::string::npos) << s.error_message();
  auto no_board = request(20);
  no_board.mutable_board()->clear_inner_cols();
  auto c2 = ctx();
  EXPECT_EQ(stub_->CalibrateCamera(c2.get(), no_board, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c2).reason(), "BOARD_INVALID");
  auto c3 = ctx();
  EXPECT_EQ(stub_->CalibrateCamera(c3.get(), v1::CalibrateCameraRequest(), &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c3).reason(), "MISSING_SOURCE");
  EXPECT_EQ(calibration_files(), 0u);
}

}  // namespace
}  // namespace spg::server::testing
