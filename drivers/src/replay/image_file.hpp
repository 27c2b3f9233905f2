#pragma once
// Reading the replay's image files without linking OpenCV's image codecs: libopencv_imgcodecs
// pulls in GDAL, GDCM, HEIF and their dependencies (over a hundred shared libraries the dynamic
// loader resolves at every start of spgd, whatever the driver). Only a replay of image folders
// reads images, so the library is loaded (dlopen) on the first read, and cv::imread is called
// through it: the same decoder, the same pixels.
#include <opencv2/core.hpp>
#include <string>

namespace spg::drivers::detail {

/// cv::imread(path, cv::IMREAD_COLOR). Empty on failure, with the reason in *error (a file that
/// does not decode, or the codec library that cannot be loaded).
cv::Mat read_colour_image(const std::string& path, std::string* error);

}  // namespace spg::drivers::detail
