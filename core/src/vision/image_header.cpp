#include "spg/vision/image_header.hpp"

#include <cstddef>

namespace spg::vision {
namespace {

using Bytes = std::string_view;

std::uint32_t byte(Bytes b, std::size_t at) { return static_cast<unsigned char>(b[at]); }

/// Unsigned integers of `width` bytes at `at`, big- or little-endian; the caller checks bounds.
std::uint32_t read_uint(Bytes b, std::size_t at, int width, bool big_endian) {
  std::uint32_t v = 0;
  for (int i = 0; i < width; ++i) {
    const int shift = 8 * (big_endian ? width - 1 - i : i);
    v |= byte(b, at + static_cast<std::size_t>(i)) << shift;
  }
  return v;
}

std::optional<EncodedImageSize> sized(std::string_view format, std::uint32_t w, std::uint32_t h) {
  if (w == 0 || h == 0) {
    return std::nullopt;
  }
  return EncodedImageSize{format, w, h};
}

// PNG: the signature, then the IHDR chunk (length, "IHDR", width, height, big-endian).
std::optional<EncodedImageSize> png(Bytes b) {
  if (b.size() < 24 || b.substr(0, 8) != Bytes("\x89PNG\r\n\x1a\n", 8) ||
      b.substr(12, 4) != "IHDR") {
    return std::nullopt;
  }
  return sized("png", read_uint(b, 16, 4, true), read_uint(b, 20, 4, true));
}

// JPEG: SOI, then marker segments up to the first start of frame (SOF0..SOF15 except DHT,
// JPG and DAC), whose segment holds precision, height, width.
std::optional<EncodedImageSize> jpeg(Bytes b) {
  if (b.size() < 4 || byte(b, 0) != 0xFF || byte(b, 1) != 0xD8) {
    return std::nullopt;
  }
  std::size_t at = 2;
  while (at < b.size()) {
    if (byte(b, at) != 0xFF) {
      return std::nullopt;  // not a marker where one must be
    }
    while (at < b.size() && byte(b, at) == 0xFF) {
      ++at;  // fill bytes
    }
    if (at >= b.size()) {
      return std::nullopt;
    }
    const std::uint32_t marker = byte(b, at++);
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {
      continue;  // markers without a segment
    }
    if (marker == 0xD9 || marker == 0xDA || at + 2 > b.size()) {
      return std::nullopt;  // end of image or scan data before any frame header
    }
    const std::size_t length = read_uint(b, at, 2, true);
    if (length < 2 || at + length > b.size()) {
      return std::nullopt;
    }
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (length < 7) {
        return std::nullopt;
      }
      return sized("jpeg", read_uint(b, at + 5, 2, true), read_uint(b, at + 3, 2, true));
    }
    at += length;
  }
  return std::nullopt;
}

// BMP: "BM", the file header (14 bytes), then the DIB header: 16-bit sizes in the OS/2 core
// header (12 bytes), signed 32-bit ones in all later headers (negative height: top-down rows).
std::optional<EncodedImageSize> bmp(Bytes b) {
  if (b.size() < 26 || b.substr(0, 2) != "BM") {
    return std::nullopt;
  }
  const std::uint32_t dib = read_uint(b, 14, 4, false);
  if (dib == 12) {
    return sized("bmp", read_uint(b, 18, 2, false), read_uint(b, 20, 2, false));
  }
  if (dib < 16) {
    return std::nullopt;
  }
  const auto w = static_cast<std::int32_t>(read_uint(b, 18, 4, false));
  const auto h = static_cast<std::int32_t>(read_uint(b, 22, 4, false));
  if (w <= 0 || h == INT32_MIN) {
    return std::nullopt;
  }
  return sized("bmp", static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h < 0 ? -h : h));
}

// TIFF: byte order, 42, the offset of the first image file directory; its ImageWidth (256) and
// ImageLength (257) entries, SHORT or LONG.
std::optional<EncodedImageSize> tiff(Bytes b) {
  if (b.size() < 8) {
    return std::nullopt;
  }
  bool big = false;
  if (b.substr(0, 4) == Bytes("II*\0", 4)) {
    big = false;
  } else if (b.substr(0, 4) == Bytes("MM\0*", 4)) {
    big = true;
  } else {
    return std::nullopt;
  }
  const std::size_t ifd = read_uint(b, 4, 4, big);
  if (ifd > b.size() || b.size() - ifd < 2) {
    return std::nullopt;
  }
  const std::size_t entries = read_uint(b, ifd, 2, big);
  std::uint32_t w = 0, h = 0;
  for (std::size_t i = 0; i < entries; ++i) {
    const std::size_t e = ifd + 2 + 12 * i;
    if (e + 12 > b.size()) {
      return std::nullopt;
    }
    const std::uint32_t tag = read_uint(b, e, 2, big);
    const std::uint32_t type = read_uint(b, e + 2, 2, big);
    if ((tag != 256 && tag != 257) || (type != 3 && type != 4)) {
      continue;
    }
    const std::uint32_t v = read_uint(b, e + 8, type == 3 ? 2 : 4, big);
    (tag == 256 ? w : h) = v;
  }
  return sized("tiff", w, h);
}

/// Whitespace or the start of a comment: what separates the numbers of a PNM header.
bool separates(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == '#';
}

// PNM: "P1".."P6", then width and height as decimal text between whitespace and comments.
std::optional<EncodedImageSize> pnm(Bytes b) {
  if (b.size() < 3 || b[0] != 'P' || b[1] < '1' || b[1] > '6' || !separates(b[2])) {
    return std::nullopt;
  }
  std::size_t at = 2;
  std::uint32_t dims[2] = {0, 0};
  for (std::uint32_t& d : dims) {
    while (at < b.size() && separates(b[at])) {
      if (b[at] == '#') {
        while (at < b.size() && b[at] != '\n' && b[at] != '\r') {
          ++at;
        }
      } else {
        ++at;
      }
    }
    std::uint64_t v = 0;
    const std::size_t start = at;
    while (at < b.size() && b[at] >= '0' && b[at] <= '9' && at - start < 10) {
      v = v * 10 + static_cast<std::uint64_t>(b[at] - '0');
      ++at;
    }
    // The number ends at whitespace or a comment: one cut short ("P5 37 2") is no size.
    if (at == start || v > UINT32_MAX || at >= b.size() || !separates(b[at])) {
      return std::nullopt;
    }
    d = static_cast<std::uint32_t>(v);
  }
  return sized("pnm", dims[0], dims[1]);
}

}  // namespace

std::optional<EncodedImageSize> encoded_image_size(std::string_view bytes) {
  for (auto* read : {png, jpeg, bmp, tiff, pnm}) {
    if (auto s = read(bytes)) {
      return s;
    }
  }
  return std::nullopt;
}

}  // namespace spg::vision
