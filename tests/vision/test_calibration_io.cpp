#include <gtest/gtest.h>

#include "spg/core/error.hpp"
#include "spg/vision/calibration.hpp"

using namespace spg::vision;

namespace {

void expect_same(const StereoCalibration& a, const StereoCalibration& b) {
  EXPECT_EQ(a.image_width, b.image_width);
  EXPECT_EQ(a.image_height, b.image_height);
  EXPECT_LT(cv::norm(a.K1 - b.K1), 1e-9);
  EXPECT_LT(cv::norm(a.K2 - b.K2), 1e-9);
  EXPECT_LT(cv::norm(a.R - b.R), 1e-12);
  EXPECT_LT(cv::norm(a.T - b.T), 1e-12);
  EXPECT_LT(cv::norm(a.D1, b.D1), 1e-12);
  EXPECT_LT(cv::norm(a.D2, b.D2), 1e-12);
}

/// Expect calibration_from_string to refuse `text` with a message naming `key`.
void expect_refused(const std::string& text, const std::string& key) {
  try {
    calibration_from_string(text);
    ADD_FAILURE() << "accepted a calibration with a bad '" << key << "'";
  } catch (const spg::InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "CALIBRATION_INVALID");
    EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos) << e.what();
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

}  // namespace

TEST(CalibrationIo, YamlAndJsonRoundTrip) {
  const StereoCalibration c = study_calibration_distorted();
  for (bool json : {false, true}) {
    const std::string text = calibration_to_string(c, json);
    EXPECT_EQ(text.find("{") == 0, json) << text.substr(0, 40);
    expect_same(calibration_from_string(text), c);
  }
}

TEST(CalibrationIo, StudyCalibrationIsTheStudyGeometry) {
  const StereoCalibration c = study_calibration();
  EXPECT_EQ(c.image_width, 1280);
  EXPECT_EQ(c.image_height, 720);
  EXPECT_DOUBLE_EQ(cv::norm(c.T), 60.0);
  // 24 mm at 190 mm spans ~126 px with f = 1000 px.
  EXPECT_NEAR(c.K1(0, 0) * 24.0 / 190.0, 126.3, 0.1);
}

TEST(CalibrationIo, MissingKeysAreNamed) {
  const std::string good = calibration_to_string(study_calibration());
  for (const std::string key : {"image_width", "image_height", "K1", "D1", "K2", "D2", "R", "T"}) {
    // Rename the key so it is missing.
    expect_refused(replace(good, key + ":", "x" + key + ":"), key);
  }
}

TEST(CalibrationIo, WrongShapesAndNonFiniteAreNamed) {
  const std::string good = calibration_to_string(study_calibration());
  // Parse the K1 block to tamper with it: rows: 3 -> rows: 2 (and drop three values).
  std::string bad_shape = good;
  const size_t k1pos = bad_shape.find("K1:");
  const size_t rows = bad_shape.find("rows: 3", k1pos);
  const size_t data = bad_shape.find("data: [", k1pos);
  ASSERT_NE(rows, std::string::npos);
  bad_shape.replace(rows, 7, "rows: 1");
  const size_t close = bad_shape.find("]", data);
  bad_shape.replace(data, close - data + 1, "data: [ 1., 0., 0. ]");
  expect_refused(bad_shape, "K1");

  std::string nan_t = good;
  const size_t tpos = nan_t.find("T:");
  const size_t tdata = nan_t.find("data: [", tpos);
  nan_t.replace(tdata, nan_t.find("]", tdata) - tdata + 1, "data: [ -60., .nan, 0. ]");
  expect_refused(nan_t, "T");

  std::string not_rotation = good;
  const size_t rpos = not_rotation.find("\nR:");
  const size_t rdata = not_rotation.find("data: [", rpos);
  not_rotation.replace(rdata, not_rotation.find("]", rdata) - rdata + 1,
                       "data: [ 2., 0., 0., 0., 1., 0., 0., 0., 1. ]");
  expect_refused(not_rotation, "R");
}

TEST(CalibrationIo, GarbageIsRefused) {
  EXPECT_THROW(calibration_from_string(""), spg::InvalidArgument);
  EXPECT_THROW(calibration_from_string("%YAML:1.0\n---\nfoo: 1\n"), spg::InvalidArgument);
  StereoCalibration c = study_calibration();
  c.T = {0, 0, 0};
  EXPECT_THROW(calibration_to_string(c), spg::InvalidArgument);
}
