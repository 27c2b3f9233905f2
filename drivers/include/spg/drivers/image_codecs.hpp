#pragma once
// OpenCV's image codecs without linking them: libopencv_imgcodecs pulls in GDAL, GDCM, HEIF and
// their dependencies (over a hundred shared libraries that the dynamic loader would resolve at
// every start of spgd, whatever it is asked to do). Only a replay of image folders and
// CalibrateCamera decode images, so the library is loaded (dlopen) on the first decode, and
// cv::imread / cv::imdecode are called through it: the same decoders, the same pixels.
#include <opencv2/core.hpp>
#include <string>

namespace spg::drivers {

/// Loads the codec library on the first call. Empty when it is loaded, otherwise why not.
std::string image_codecs_error();

/// cv::imread(path, cv::IMREAD_COLOR). Empty on failure, with the reason in *error (a file that
/// does not decode, or the codec library that cannot be loaded).
cv::Mat read_colour_image(const std::string& path, std::string* error);

/// cv::imdecode(bytes, cv::IMREAD_COLOR). Empty on failure, with the reason in *error. A
/// cv::Exception of the decoder is passed on, as from cv::imdecode itself.
cv::Mat decode_colour_image(const std::string& bytes, std::string* error);

}  // namespace spg::drivers
