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
    EXPECT_EQ(text.find('{') == 0, json) << text.substr(0, 40);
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
  const size_t close = bad_shape.find(']', data);
  bad_shape.replace(data, close - data + 1, "data: [ 1., 0., 0. ]");
  expect_refused(bad_shape, "K1");

  std::string nan_t = good;
  const size_t tpos = nan_t.find("T:");
  const size_t tdata = nan_t.find("data: [", tpos);
  nan_t.replace(tdata, nan_t.find(']', tdata) - tdata + 1, "data: [ -60., .nan, 0. ]");
  expect_refused(nan_t, "T");

  std::string not_rotation = good;
  const size_t rpos = not_rotation.find("\nR:");
  const size_t rdata = not_rotation.find("data: [", rpos);
  not_rotation.replace(rdata, not_rotation.find(']', rdata) - rdata + 1,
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

// Found by fuzz_stereo_calibration (tests/fuzz/regressions/stereo_calibration/): a document whose
// top level is a sequence made cv::FileStorage::operator[] throw cv::Exception out of the parser.
TEST(CalibrationIo, TopLevelSequenceIsRefusedWithTheReason) {
  for (const std::string text : {"%YAML:1.0\n---\n- 1\n", "%YAML:1.0\n- image_width\n"}) {
    try {
      calibration_from_string(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const spg::InvalidArgument& e) {
      EXPECT_EQ(e.reason(), "CALIBRATION_INVALID");
      EXPECT_NE(std::string(e.what()).find("mapping"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InvalidArgument: " << e.what();
    }
  }
}

// Found by fuzz_stereo_calibration: a matrix declaring huge rows/cols made OpenCV allocate them
// (48 GB, out of memory under ASan) before it noticed the data did not match. The sides are
// capped (docs/vision.md) and checked before anything is allocated.
TEST(CalibrationIo, HugeMatrixSizesAreRefusedBeforeAllocating) {
  const std::string good = calibration_to_string(study_calibration());
  for (const std::string& dims :
       {std::string("rows: 3\n   cols: 4294967295"), std::string("rows: 100000\n   cols: 100000"),
        std::string("rows: -3\n   cols: 3")}) {
    const std::string text = replace(good, "rows: 3\n   cols: 3", dims);  // the first: K1
    try {
      calibration_from_string(text);
      ADD_FAILURE() << "accepted " << dims;
    } catch (const spg::InvalidArgument& e) {
      EXPECT_EQ(e.reason(), "CALIBRATION_INVALID");
      EXPECT_NE(std::string(e.what()).find("'K1' rows and cols must be 1..16"), std::string::npos)
          << e.what();
    }
  }
}

TEST(CalibrationIo, TextOverOneMebibyteIsRefused) {
  std::string text = calibration_to_string(study_calibration());
  text += "# " + std::string((1u << 20) - text.size() - 3, 'x') + "\n";
  ASSERT_EQ(text.size(), 1u << 20);
  EXPECT_NO_THROW(calibration_from_string(text));
  text += "\n";
  try {
    calibration_from_string(text);
    ADD_FAILURE() << "accepted 1 MiB + 1 byte";
  } catch (const spg::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 1048576 bytes"), std::string::npos)
        << e.what();
  }
}

// Found by fuzz_stereo_calibration: an empty key after another key in a mapping makes OpenCV
// 4.6's YAML reader throw std::length_error (not cv::Exception) out of FileStorage::open.
TEST(CalibrationIo, EmptyKeyInAMappingIsRefusedWithTheReason) {
  try {
    calibration_from_string("%YAML:1.0\n---\nK1:\n   rows: 3\n   :x\n");
    ADD_FAILURE() << "accepted an empty key";
  } catch (const spg::InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "CALIBRATION_INVALID");
    EXPECT_NE(std::string(e.what()).find("cannot parse"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InvalidArgument: " << e.what();
  }
}

// Found by fuzz_stereo_calibration: OpenCV 4.6's YAML reader spins forever when a line starting
// with '-' follows the end of the first document ('...', a dedent, or text after a flow map).
// The parser now accepts one block mapping at column 0 after '%YAML' and '---' (docs/vision.md).
TEST(CalibrationIo, YamlAfterTheEndOfTheDocumentIsRefusedNotHung) {
  for (const std::string text : {"%YAML:1.0\n---\na: 1\n...\n-\n", "%YAML:1.0\n-----0\n-\n-\n",
                                 "%YAML:1.0\n---\n{a: 1}\nx\n-\n"}) {
    EXPECT_THROW(calibration_from_string(text), spg::InvalidArgument) << text;
  }
}

TEST(CalibrationIo, OnlyOneYamlDocumentAsOpenCvWritesItIsRead) {
  const std::string good = calibration_to_string(study_calibration());
  const auto refused = [](const std::string& text, const std::string& why) {
    try {
      calibration_from_string(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const spg::InvalidArgument& e) {
      EXPECT_EQ(e.reason(), "CALIBRATION_INVALID");
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused(good + "...\n---\nimage_width: 2\n", "one YAML document");
  refused(good + "---\n", "one YAML document");
  refused(replace(good, "---\n", "--- {image_width: 1}\n"), "'---' alone");
  refused(replace(good, "---\nimage_width", "---\n  image_width"), "mapping at column 0");
  refused("<?xml version=\"1.0\"?>\n<opencv_storage><a>1</a></opencv_storage>\n", "XML");
}

// Found by fuzz_stereo_calibration (a 233-byte timeout in the deploy/test.sh run): OpenCV 4.6's
// base64 reader (`!!binary`) spins forever on some garbage. The calibration never needs a tag
// other than `!!opencv-matrix`, nor base64 data in JSON, so both are refused before OpenCV.
TEST(CalibrationIo, BinaryTagsAndBase64AreRefusedNotHung) {
  const std::string hang = "%YAML:1.0\n---\ni: !!binary " + std::string(33, '[') + "\b";
  for (const std::string& text : {hang, std::string("%YAML:1.0\n---\nK1: !!str x\n"),
                                  std::string("{\"K1\": \"$base64$AAAA\"}")}) {
    try {
      calibration_from_string(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const spg::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("tag"), std::string::npos) << e.what();
    }
  }
}
