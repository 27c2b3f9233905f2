#pragma once
// The size of an encoded image read from its header alone, before anything is decoded: an
// uploaded image (CalibrateCamera) is bounded in pixels before OpenCV allocates for it. A PNG
// of a few megabytes can declare 30000 x 30000 pixels (2.7 GB once decoded); OpenCV's own
// bound (2^30 pixels per image) is far above what a daemon should allocate per request.
//
// The formats read are the ones calibration views come in: PNG, JPEG (baseline, progressive,
// lossless), BMP, TIFF (the first image of a little- or big-endian TIFF) and binary or ASCII
// PNM (PBM, PGM, PPM). Any other format, or a header that is cut short or declares no size,
// gives no size: the caller refuses it (a decoder we do not need is not reached at all).
#include <cstdint>
#include <optional>
#include <string_view>

namespace spg::vision {

struct EncodedImageSize {
  std::string_view format;  ///< "png", "jpeg", "bmp", "tiff", "pnm"
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint64_t pixels() const { return std::uint64_t{width} * height; }
};

/// The declared size of the encoded image in `bytes`; nullopt for another format, a truncated
/// or malformed header, or a zero width or height.
std::optional<EncodedImageSize> encoded_image_size(std::string_view bytes);

}  // namespace spg::vision
