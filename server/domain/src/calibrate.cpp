// CalibrateCamera: chessboard views (image files, or frames captured from the driver's camera)
// -> vision::calibrate_stereo -> refusal rules -> calibration file, storage, active pipeline.
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "oplog.hpp"
#include "spg/domain/validate.hpp"
#include "spg/drivers/image_codecs.hpp"
#include "spg/vision/calibration.hpp"
#include "spg/vision/image_header.hpp"

namespace spg::domain {
namespace {

constexpr std::uint32_t kMaxViews = 200;
constexpr std::uint32_t kMaxIntervalMs = 60000;
/// The chessboard is searched in views downscaled to this longer side (1280x720 -> 640x360; the
/// corners are refined at full size): a failed search, e.g. a wrong board size, is then about 4x
/// shorter (docs/hardware-camera.md).
constexpr int kBoardSearchMaxSidePx = 640;
/// No board in any of the first views: a wrong board size (or no board); stop there.
constexpr int kBoardSearchGiveUpAfter = 3;

/// A refusal: INVALID_ARGUMENT naming the field for image files (the caller's data),
/// FAILED_PRECONDITION for captured views (the scene in front of the camera).
[[noreturn]] void refuse(bool captured, const std::string& reason, const std::string& message) {
  if (captured) throw FailedPrecondition(reason, message);
  throw InvalidField("images", reason, message);
}

vision::BoardSpec board_of(const ChessboardSpec& b) {
  if (b.inner_cols < 3 || b.inner_rows < 3 || b.inner_cols > 100 || b.inner_rows > 100 ||
      b.inner_cols == b.inner_rows)
    throw InvalidField("board", "BOARD_INVALID",
                       "the chessboard needs 3..100 inner corners per side, cols != rows (got " +
                           std::to_string(b.inner_cols) + "x" + std::to_string(b.inner_rows) + ")");
  require_positive("board.square_mm", b.square_mm);
  return {b.inner_cols, b.inner_rows, b.square_mm};
}

/// Uploaded images are bounded in pixels from their headers, before anything is decoded: one
/// image at most kMaxImageSidePx a side and kMaxImagePixels in all (a side-by-side 8192 x 4096
/// pair fits), a request at most kMaxRequestPixels (the views are kept in grey, one byte a
/// pixel: 512 MiB; 200 pairs of 1280 x 720 take 369 Mpx). docs/api.md, "Limits".
constexpr std::uint32_t kMaxImageSidePx = 16384;
constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 25;
constexpr std::uint64_t kMaxRequestPixels = std::uint64_t{1} << 29;

std::string image_name(std::size_t index, const char* which) {
  return "pair " + std::to_string(index) + ": the " + which + " image";
}

/// The declared size of one uploaded image, checked against the per-image bounds.
vision::EncodedImageSize declared_size(const std::string& bytes, std::size_t index,
                                       const char* which) {
  const auto size = vision::encoded_image_size(bytes);
  if (!size)
    throw InvalidField("images", "IMAGE_UNREADABLE",
                       image_name(index, which) +
                           " is not a PNG, JPEG, BMP, TIFF or PNM file with a readable size");
  if (size->width > kMaxImageSidePx || size->height > kMaxImageSidePx ||
      size->pixels() > kMaxImagePixels)
    throw InvalidField("images", "IMAGE_TOO_LARGE",
                       image_name(index, which) + " is " + std::to_string(size->width) + "x" +
                           std::to_string(size->height) + " pixels; at most " +
                           std::to_string(kMaxImageSidePx) + " a side and " +
                           std::to_string(kMaxImagePixels) + " pixels");
  return *size;
}

/// Every image's declared size is read before any is decoded: a request beyond the pixel
/// budget is refused without allocating for it.
std::vector<std::pair<vision::EncodedImageSize, vision::EncodedImageSize>> declared_sizes(
    const CalibrationImages& images) {
  std::vector<std::pair<vision::EncodedImageSize, vision::EncodedImageSize>> sizes;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < images.pairs.size(); ++i) {
    const EncodedImagePair& p = images.pairs[i];
    auto s1 = declared_size(p.cam1, i, p.cam2.empty() ? "side-by-side" : "camera 1");
    auto s2 = p.cam2.empty() ? vision::EncodedImageSize{} : declared_size(p.cam2, i, "camera 2");
    total += s1.pixels() + s2.pixels();
    if (total > kMaxRequestPixels)
      throw InvalidField("images", "IMAGE_TOO_LARGE",
                         "the images up to pair " + std::to_string(i) + " have " +
                             std::to_string(total) + " pixels; a request may have at most " +
                             std::to_string(kMaxRequestPixels));
    sizes.emplace_back(s1, s2);
  }
  return sizes;
}

/// Decodes one image whose declared size was checked, and keeps it in grey (what the board
/// search converts it to: the same cv::cvtColor, so the same corners).
cv::Mat decode(const std::string& bytes, const vision::EncodedImageSize& declared,
               std::size_t index, const char* which) {
  if (const std::string why = drivers::image_codecs_error(); !why.empty())
    throw Unavailable("IMAGE_CODECS_UNAVAILABLE", why);  // the library, not the image
  cv::Mat m;
  std::string why;
  try {
    m = drivers::decode_colour_image(bytes, &why);
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.empty())
    throw InvalidField("images", "IMAGE_UNREADABLE",
                       image_name(index, which) + " is not an image file OpenCV can decode");
  // EXIF orientation may turn a JPEG a quarter; its pixel count stays the declared one.
  if (m.total() != declared.pixels())
    throw InvalidField("images", "IMAGE_UNREADABLE",
                       image_name(index, which) + " declares " + std::to_string(declared.width) +
                           "x" + std::to_string(declared.height) + " pixels but decodes to " +
                           std::to_string(m.cols) + "x" + std::to_string(m.rows));
  cv::Mat grey;
  cv::cvtColor(m, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

std::vector<vision::StereoImages> decode_pairs(const CalibrationImages& images) {
  const auto sizes = declared_sizes(images);
  std::vector<vision::StereoImages> views;
  for (std::size_t i = 0; i < images.pairs.size(); ++i) {
    const EncodedImagePair& p = images.pairs[i];
    vision::StereoImages v;
    v.cam1 = decode(p.cam1, sizes[i].first, i, p.cam2.empty() ? "side-by-side" : "camera 1");
    if (p.cam2.empty()) {
      if (v.cam1.cols % 2 != 0)
        throw InvalidField(
            "images", "IMAGE_SIZE_MISMATCH",
            "pair " + std::to_string(i) + ": a side-by-side image needs an even width");
      const cv::Mat both = v.cam1;
      v.cam1 = both.colRange(0, both.cols / 2).clone();
      v.cam2 = both.colRange(both.cols / 2, both.cols).clone();
    } else {
      v.cam2 = decode(p.cam2, sizes[i].second, i, "camera 2");
    }
    const cv::Size size = views.empty() ? v.cam1.size() : views.front().cam1.size();
    if (v.cam1.size() != size || v.cam2.size() != size)
      throw InvalidField("images", "IMAGE_SIZE_MISMATCH",
                         "pair " + std::to_string(i) + ": images of another size than pair 0's " +
                             std::to_string(size.width) + "x" + std::to_string(size.height));
    views.push_back(std::move(v));
  }
  return views;
}

std::string join(const std::vector<int>& v) {
  std::string s;
  for (int i : v) s += (s.empty() ? "" : ", ") + std::to_string(i);
  return s.empty() ? "none" : s;
}

StoredCalibration record_of(const vision::CalibrationReport& rep, std::size_t inputs,
                            const std::vector<std::string>& names) {
  StoredCalibration c;
  const vision::StereoCalibration& k = rep.calibration;
  c.image_width = k.image_width;
  c.image_height = k.image_height;
  for (int i = 0; i < 9; ++i) {
    c.k1[i] = k.K1.val[i];
    c.k2[i] = k.K2.val[i];
    c.r[i] = k.R.val[i];
  }
  c.d1.assign(k.D1.begin<double>(), k.D1.end<double>());
  c.d2.assign(k.D2.begin<double>(), k.D2.end<double>());
  c.t_mm = {k.T[0], k.T[1], k.T[2]};
  c.baseline_mm = cv::norm(k.T);
  c.rms_px = rep.rms_px;
  c.calibration_yaml = vision::calibration_to_string(k);
  for (std::size_t i = 0; i < inputs; ++i) {
    CalibrationViewReport v;
    v.index = static_cast<std::uint32_t>(i);
    v.name = i < names.size() ? names[i] : "";
    v.reason = "BOARD_NOT_FOUND";
    c.views.push_back(v);
  }
  for (std::size_t j = 0; j < rep.used_views.size(); ++j) {
    CalibrationViewReport& v = c.views[static_cast<std::size_t>(rep.used_views[j])];
    v.used = true;
    v.rms_px = rep.view_rms_px[j];
    v.reason = rep.view_rms_px[j] > rep.flag_rms_px ? "HIGH_ERROR" : "";
  }
  return c;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw Unavailable("FILE_UNWRITABLE", "cannot write '" + tmp.string() + "'");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw Unavailable("FILE_UNWRITABLE", "cannot rename '" + tmp.string() + "': " + ec.message());
}

}  // namespace

std::vector<vision::StereoImages> Controller::capture_views(const CameraCaptureViews& capture,
                                                            const CallContext& ctx, const Op& op) {
  require_in_range("capture.views", capture.views, 3, kMaxViews, "TOO_MANY_VIEWS");
  require_in_range("capture.interval_ms", capture.interval_ms, 0, kMaxIntervalMs,
                   "INTERVAL_OUT_OF_RANGE");
  if (!driver_.capabilities().camera_gives_images)
    throw FailedPrecondition("NO_CAMERA_IMAGES", "the driver's camera gives no images");
  return owner_.perform("CalibrateCamera", op.id, ctx.cancelled, [&](procedures::Motion& m) {
    std::vector<vision::StereoImages> views;
    for (std::uint32_t i = 0; i < capture.views; ++i) {
      m.check_interrupt("camera calibration capture");
      if (i > 0) m.device().sleep_for_s(capture.interval_ms / 1000.0);
      const drivers::Result<drivers::Frame> f = m.device().capture();
      procedures::throw_if_failed(f.status, "capture for the camera calibration");
      if (!f.value.images)
        throw FailedPrecondition("NO_CAMERA_IMAGES", "the driver's frame carries no images");
      views.push_back(*f.value.images);
      m.set_progress(i + 1, capture.views);
    }
    return views;
  });
}

CalibrateCameraOutcome Controller::calibrate_camera(const CalibrateCameraCommand& command,
                                                    const CallContext& ctx) {
  return logged("CalibrateCamera", ctx, [&](Op& op) {
    const vision::BoardSpec board = board_of(command.board);
    require_positive("max_rms_px", command.max_rms_px);
    require_in_range("min_views", command.min_views, 3, kMaxViews, "MIN_VIEWS_OUT_OF_RANGE");
    const auto* images = std::get_if<CalibrationImages>(&command.source);
    const bool captured = images == nullptr;
    std::vector<std::string> names;
    std::vector<vision::StereoImages> views;
    if (images) {
      if (images->pairs.size() > kMaxViews)
        throw InvalidField("images", "TOO_MANY_VIEWS",
                           "at most " + std::to_string(kMaxViews) + " image pairs");
      for (const auto& p : images->pairs) names.push_back(p.name);
      views = decode_pairs(*images);
    } else {
      views = capture_views(std::get<CameraCaptureViews>(command.source), ctx, op);
    }
    if (views.size() < command.min_views)
      refuse(captured, "TOO_FEW_VIEWS",
             std::to_string(views.size()) + " views given, at least " +
                 std::to_string(command.min_views) + " are needed");
    const auto camera = driver_.calibration();
    const cv::Size size = views.front().cam1.size();
    if (camera && (camera->image_width != size.width || camera->image_height != size.height))
      refuse(captured, "IMAGE_SIZE_MISMATCH",
             "the views are " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                 ", the camera's are " + std::to_string(camera->image_width) + "x" +
                 std::to_string(camera->image_height));

    // Strict (image files without skip_views_without_board): the first view without the board
    // is the refusal; otherwise once fewer than min_views can still have it, or when none of the
    // first views has it. The search stops there instead of looking through the remaining views.
    const bool strict = !captured && !command.skip_views_without_board;
    vision::BoardSearch search;
    search.search_max_side_px = kBoardSearchMaxSidePx;
    search.give_up_after_missing_first = kBoardSearchGiveUpAfter;
    search.max_missing_views =
        strict ? 0 : static_cast<int>(views.size()) - static_cast<int>(command.min_views);
    vision::CalibrationReport rep;
    try {
      rep = vision::calibrate_stereo(views, board, search);
    } catch (const InvalidArgument& e) {  // the search stopped, or the board in fewer than 3
      refuse(captured, strict ? "BOARD_NOT_FOUND" : e.reason(),
             std::string(e.what()) + " (board " + std::to_string(board.inner_cols) + "x" +
                 std::to_string(board.inner_rows) + " inner corners)" +
                 (strict ? "; set skip_views_without_board to leave such views out" : ""));
    }
    if (!rep.rejected_views.empty() && !captured && !command.skip_views_without_board)
      refuse(captured, "BOARD_NOT_FOUND",
             "the " + std::to_string(board.inner_cols) + "x" + std::to_string(board.inner_rows) +
                 " board was not found in both images of view(s) " + join(rep.rejected_views) +
                 " (set skip_views_without_board to leave them out)");
    if (rep.used_views.size() < command.min_views)
      refuse(captured, "TOO_FEW_VIEWS",
             "the board was found in " + std::to_string(rep.used_views.size()) + " of " +
                 std::to_string(views.size()) + " views (not in " + join(rep.rejected_views) +
                 "), at least " + std::to_string(command.min_views) + " are needed");
    if (rep.rms_px > command.max_rms_px)
      refuse(captured, "RMS_TOO_HIGH",
             "the RMS reprojection error is " + fmt_num(rep.rms_px) + " px, above " +
                 fmt_num(command.max_rms_px) +
                 " px (views with a high error: " + join(rep.flagged_views) + ")");
    auto pipeline = std::make_shared<const vision::StereoPipeline>(rep.calibration);

    StoredCalibration c = record_of(rep, views.size(), names);
    c.name = command.name.empty() ? "calibration " + op.id : command.name;
    c.source = captured ? "capture" : "images";
    c.board = command.board;
    check_caller(ctx, "the camera calibration");
    std::filesystem::path file;
    if (!settings_.calibration_dir.empty()) {
      file = std::filesystem::path(settings_.calibration_dir) / ("stereo-" + op.id + ".yml");
      write_text(file, c.calibration_yaml);
      c.file_path = file.string();
    }
    try {
      c = storage_.add_calibration(std::move(c), true, op.id);
    } catch (...) {
      std::error_code ec;
      if (!file.empty()) std::filesystem::remove(file, ec);
      throw;
    }
    set_pipeline(std::move(pipeline));
    op.result_id = c.id;
    op.closed = true;
    spdlog::info("{}: camera calibration {} active (RMS {:.3f} px, baseline {:.2f} mm)", op.id,
                 c.id, c.rms_px, c.baseline_mm);
    return CalibrateCameraOutcome{std::move(c), op.id};
  });
}

}  // namespace spg::domain
