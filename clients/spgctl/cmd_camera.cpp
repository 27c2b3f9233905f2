// calibrate-camera: stereo calibration from a folder of chessboard image pairs or from views the
// daemon captures with its camera.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "app.hpp"
#include "format.hpp"
#include "output.hpp"

namespace spg::ctl {

namespace {

namespace fs = std::filesystem;

struct CalibrateArgs {
  std::string images;
  unsigned capture = 0;
  unsigned interval_ms = 2000;
  std::string board;  // "9x6"
  double square_mm = 0.0;
  std::string name;
  double max_rms_px = 0.0;
  unsigned min_views = 0;
  bool skip = false;
  std::string out;
};

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"})
    if (ext == e) return true;
  return false;
}

/// "<x>_cam1" -> ("<x>", 1), "<x>_right" -> ("<x>", 2), other -> (stem, 0).
std::pair<std::string, int> side_of(const std::string& stem) {
  for (const auto& [suffix, cam] : std::vector<std::pair<std::string, int>>{
           {"_cam1", 1}, {"_left", 1}, {"_cam2", 2}, {"_right", 2}})
    if (stem.size() > suffix.size() &&
        stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
      return {stem.substr(0, stem.size() - suffix.size()), cam};
  return {stem, 0};
}

void parse_board(const std::string& text, v1::ChessboardSpec* board) {
  unsigned cols = 0, rows = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &cols, &x, &rows, &extra) != 3 ||
      (x != 'x' && x != 'X'))
    throw UsageError("calibrate-camera: --board must be COLSxROWS inner corners, e.g. 9x6; got '" +
                     text + "'");
  board->set_inner_cols(cols);
  board->set_inner_rows(rows);
}

void print_calibration(std::ostream& out, const v1::CameraCalibration& c) {
  Fields f;
  f.add("id", c.id() + (c.active() ? " (active)" : ""));
  f.add("name", c.name());
  f.add("source", c.source());
  f.add("image size", std::to_string(c.image_width()) + " x " + std::to_string(c.image_height()));
  f.add("rms", num(c.rms_px(), 4) + " px");
  f.add("baseline", num(c.baseline_mm(), 3) + " mm");
  if (c.k1_size() == 9 && c.k2_size() == 9) {
    f.add("camera 1 fx fy cx cy", num(c.k1(0), 2) + " " + num(c.k1(4), 2) + " " + num(c.k1(2), 2) +
                                      " " + num(c.k1(5), 2) + " px");
    f.add("camera 2 fx fy cx cy", num(c.k2(0), 2) + " " + num(c.k2(4), 2) + " " + num(c.k2(2), 2) +
                                      " " + num(c.k2(5), 2) + " px");
  }
  f.add("file", c.file_path().empty() ? "-" : c.file_path());
  f.add("created", time_text(c.create_time()));
  f.print(out);
  Table t({"view", "name", "used", "rms px", "note"});
  for (const auto& v : c.views())
    t.add({std::to_string(v.index()), v.name().empty() ? "-" : v.name(), v.used() ? "yes" : "no",
           v.used() ? num(v.rms_px(), 4) : "-", v.reason().empty() ? "-" : v.reason()});
  t.print(out);
}

void calibrate(Context& ctx, const CalibrateArgs& a) {
  v1::CalibrateCameraRequest request;
  parse_board(a.board, request.mutable_board());
  request.mutable_board()->set_square_mm(a.square_mm);
  if (!a.images.empty()) {
    for (const auto& files : image_pairs_in(a.images)) {
      auto* p = request.mutable_images()->add_pairs();
      p->set_cam1(read_text_file(files.cam1));
      if (!files.cam2.empty()) p->set_cam2(read_text_file(files.cam2));
      p->set_name(fs::path(files.cam1).filename().string());
    }
  } else {
    request.mutable_capture()->set_views(a.capture);
    request.mutable_capture()->set_interval_ms(a.interval_ms);
  }
  request.set_name(a.name);
  request.set_max_rms_px(a.max_rms_px);
  request.set_min_views(a.min_views);
  request.set_skip_views_without_board(a.skip);
  const auto r = ctx.client().calibrate_camera(request);
  if (!a.out.empty()) {
    std::ofstream file(a.out, std::ios::trunc);
    file << r.calibration().calibration_yaml();
    if (!file) throw LocalError("cannot write " + a.out);
  }
  ctx.print(r, [&] { print_calibration(ctx.out, r.calibration()); });
}

}  // namespace

std::vector<ImagePairFiles> image_pairs_in(const std::string& folder) {
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) throw LocalError("cannot read the folder " + folder + ": " + ec.message());
  std::vector<fs::path> files;
  for (const auto& e : it)
    if (e.is_regular_file() && is_image(e.path())) files.push_back(e.path());
  struct Entry {
    ImagePairFiles files;
    bool split = false;  // from <x>_cam1 / <x>_cam2
  };
  std::map<std::string, Entry> entries;  // by name: the order of the views
  for (const auto& f : files) {
    const auto [base, cam] = side_of(f.stem().string());
    if (cam == 0) {
      entries[f.filename().string()].files.cam1 = f.string();
      continue;
    }
    Entry& e = entries[base + f.extension().string() + '\x01'];  // apart from a side-by-side
    e.split = true;
    (cam == 1 ? e.files.cam1 : e.files.cam2) = f.string();
  }
  std::vector<ImagePairFiles> out;
  for (const auto& [key, e] : entries) {
    if (e.split && e.files.cam1.empty())
      throw LocalError("camera 2 image " + e.files.cam2 + " has no camera 1 image");
    if (e.split && e.files.cam2.empty())
      throw LocalError("camera 1 image " + e.files.cam1 + " has no camera 2 image");
    out.push_back(e.files);
  }
  if (out.empty()) throw LocalError("no image files (png, jpg, bmp, tif) in " + folder);
  return out;
}

void add_camera_commands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand(
      "calibrate-camera",
      "calibrate the stereo camera from chessboard views; the result becomes the active one");
  auto* images = cmd->add_option(
      "--images", a->images,
      "folder of image pairs: <x>_cam1.png + <x>_cam2.png (or _left/_right), or side-by-side "
      "images");
  auto* capture = cmd->add_option("--capture", a->capture,
                                  "capture this many views with the daemon's camera instead");
  images->excludes(capture);
  cmd->add_option("--interval-ms", a->interval_ms, "between captured views (move the board)")
      ->needs(capture)
      ->capture_default_str();
  cmd->add_option("--board", a->board, "inner corners COLSxROWS, e.g. 9x6")->required();
  cmd->add_option("--square-mm", a->square_mm, "side of one square, mm")->required();
  cmd->add_option("--name", a->name, "name of the calibration");
  cmd->add_option("--max-rms", a->max_rms_px, "refuse above this RMS, px (0: server's 1.0)");
  cmd->add_option("--min-views", a->min_views, "fewest views with the board (0: server's 10)");
  cmd->add_flag("--skip-views-without-board", a->skip,
                "leave out pairs where the board is not found (else they refuse the set)");
  cmd->add_option("--out", a->out, "also write the calibration file here");
  cmd->callback([&ctx, a, images, capture] {
    if (images->count() == 0 && capture->count() == 0)
      throw UsageError("calibrate-camera: give --images FOLDER or --capture N");
    calibrate(ctx, *a);
  });
}

}  // namespace spg::ctl
