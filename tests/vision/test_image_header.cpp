// encoded_image_size against files written by OpenCV's encoders (libpng, libjpeg, libtiff and
// OpenCV's own BMP and PNM writers): the size read from the header is the size encoded, and the
// size OpenCV decodes. Hand-made headers cover what OpenCV does not write (big-endian TIFF,
// top-down BMP, PNM comments); cut or foreign headers give no size.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "spg/vision/image_header.hpp"

namespace {

using spg::vision::encoded_image_size;

std::string encode(const std::string& ext, const cv::Mat& m, const std::vector<int>& params = {}) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(ext, m, bytes, params)) << ext;
  return {bytes.begin(), bytes.end()};
}

struct Case {
  const char* ext;
  std::vector<int> params;
  int channels;
  const char* format;
};

TEST(ImageHeader, ReadsTheSizeOfEveryFormatOpenCvWritesThatCalibrationUses) {
  const std::vector<Case> cases = {
      {".png", {}, 3, "png"},   {".png", {}, 1, "png"},
      {".jpg", {}, 3, "jpeg"},  {".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1}, 3, "jpeg"},
      {".jpg", {}, 1, "jpeg"},  {".bmp", {}, 3, "bmp"},
      {".tiff", {}, 3, "tiff"}, {".pgm", {}, 1, "pnm"},
      {".ppm", {}, 3, "pnm"},   {".pgm", {cv::IMWRITE_PXM_BINARY, 0}, 1, "pnm"},
  };
  for (const Case& c : cases) {
    for (const cv::Size size : {cv::Size(37, 23), cv::Size(1280, 720), cv::Size(1, 300)}) {
      cv::Mat m(size, CV_8UC(c.channels));
      cv::randu(m, 0, 255);
      const std::string bytes = encode(c.ext, m, c.params);
      const auto got = encoded_image_size(bytes);
      ASSERT_TRUE(got.has_value()) << c.ext << " " << size;
      EXPECT_EQ(got->format, c.format) << c.ext;
      EXPECT_EQ(got->width, static_cast<std::uint32_t>(size.width)) << c.ext;
      EXPECT_EQ(got->height, static_cast<std::uint32_t>(size.height)) << c.ext;
      const cv::Mat back = cv::imdecode(std::vector<unsigned char>(bytes.begin(), bytes.end()),
                                        cv::IMREAD_UNCHANGED);
      EXPECT_EQ(back.size(), size) << c.ext;
    }
  }
}

TEST(ImageHeader, HandMadeHeadersOpenCvDoesNotWrite) {
  // Big-endian TIFF: the first directory has ImageWidth as SHORT 300, ImageLength as LONG 70000.
  const std::string tiff_be = std::string("MM\0*\0\0\0\x08\0\x02", 10) +
                              std::string("\x01\x00\x00\x03\x00\x00\x00\x01\x01\x2c\x00\x00", 12) +
                              std::string("\x01\x01\x00\x04\x00\x00\x00\x01\x00\x01\x11\x70", 12);
  auto t = encoded_image_size(tiff_be);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->width, 300u);
  EXPECT_EQ(t->height, 70000u);

  // A top-down BMP (negative height), 5 x 7.
  std::string bmp = "BM" + std::string(12, '\0') + std::string("\x28\0\0\0", 4) +
                    std::string("\x05\0\0\0", 4) + std::string("\xf9\xff\xff\xff", 4);
  auto b = encoded_image_size(bmp);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->width, 5u);
  EXPECT_EQ(b->height, 7u);

  // PNM with comments between the numbers.
  auto p = encoded_image_size("P5\n# made by hand\n  640 # the width\n480\n255\n");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->width, 640u);
  EXPECT_EQ(p->height, 480u);

  // A PNG whose IHDR declares 30000 x 30000 (the decompression-bomb case) is read as declared.
  std::string png = encode(".png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
  for (int at : {16, 20}) {
    png.replace(static_cast<std::size_t>(at), 4, std::string("\0\0\x75\x30", 4));
  }
  auto big = encoded_image_size(png);
  ASSERT_TRUE(big.has_value());
  EXPECT_EQ(big->pixels(), 900000000u);
}

TEST(ImageHeader, CutForeignOrSizelessHeadersGiveNoSize) {
  const cv::Mat m(23, 37, CV_8UC1, cv::Scalar(7));
  for (const char* ext : {".png", ".jpg", ".bmp", ".tiff", ".pgm"}) {
    const std::string bytes = encode(ext, m);
    ASSERT_TRUE(encoded_image_size(bytes).has_value()) << ext;
    // A file cut short gives no size, or the right one: never a wrong one.
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const auto s = encoded_image_size(std::string_view(bytes).substr(0, n));
      if (s) {
        EXPECT_EQ(s->width * 1000 + s->height, 37023u) << ext << " cut at " << n;
      }
    }
    EXPECT_FALSE(encoded_image_size(std::string_view(bytes).substr(0, 8)).has_value()) << ext;
  }
  EXPECT_FALSE(encoded_image_size("").has_value());
  EXPECT_FALSE(encoded_image_size("not an image").has_value());
  EXPECT_FALSE(encoded_image_size(std::string("GIF89a") + std::string(64, '\0')).has_value());
  EXPECT_FALSE(encoded_image_size("P5\n0 480\n255\n").has_value());            // zero width
  EXPECT_FALSE(encoded_image_size("P5\n99999999999 480\n255\n").has_value());  // 11 digits
  EXPECT_FALSE(
      encoded_image_size(std::string("\xff\xd8\xff\xda\0\x02", 6)).has_value());  // scan first
}

}  // namespace
