#include "spg/wire/convert_camera.hpp"

#include <algorithm>

#include "spg/core/error.hpp"
#include "spg/wire/convert.hpp"

namespace spg::wire {
namespace {

template <class Field, class Values>
void put(Field* field, const Values& values) {
  field->Reserve(static_cast<int>(values.size()));
  for (double v : values) field->Add(v);
}

template <std::size_t N, class Field>
std::array<double, N> fixed(const Field& field, const char* what) {
  if (static_cast<std::size_t>(field.size()) != N)
    throw Error("STORAGE_CORRUPT", std::string("stored calibration: ") + what + " has " +
                                       std::to_string(field.size()) + " values, not " +
                                       std::to_string(N));
  std::array<double, N> out{};
  std::copy(field.begin(), field.end(), out.begin());
  return out;
}

}  // namespace

v1::ChessboardSpec to_proto(const domain::ChessboardSpec& b) {
  v1::ChessboardSpec out;
  out.set_inner_cols(static_cast<std::uint32_t>(b.inner_cols));
  out.set_inner_rows(static_cast<std::uint32_t>(b.inner_rows));
  out.set_square_mm(b.square_mm);
  return out;
}

v1::CameraCalibration to_proto(const domain::StoredCalibration& c) {
  v1::CameraCalibration out;
  out.set_id(c.id);
  out.set_name(c.name);
  out.set_source(c.source);
  set_time(out.mutable_create_time(), c.created_unix_ms);
  out.set_active(c.active);
  out.set_image_width(static_cast<std::uint32_t>(c.image_width));
  out.set_image_height(static_cast<std::uint32_t>(c.image_height));
  put(out.mutable_k1(), c.k1);
  put(out.mutable_d1(), c.d1);
  put(out.mutable_k2(), c.k2);
  put(out.mutable_d2(), c.d2);
  put(out.mutable_r(), c.r);
  put(out.mutable_t_mm(), c.t_mm);
  out.set_baseline_mm(c.baseline_mm);
  out.set_rms_px(c.rms_px);
  *out.mutable_board() = to_proto(c.board);
  for (const auto& v : c.views) {
    auto* view = out.add_views();
    view->set_index(v.index);
    view->set_name(v.name);
    view->set_used(v.used);
    view->set_rms_px(v.rms_px);
    view->set_reason(v.reason);
  }
  out.set_calibration_yaml(c.calibration_yaml);
  out.set_file_path(c.file_path);
  return out;
}

domain::StoredCalibration stored_calibration_from_proto(const v1::CameraCalibration& m) {
  domain::StoredCalibration c;
  c.id = m.id();
  c.name = m.name();
  c.source = m.source();
  c.created_unix_ms = unix_ms(m.create_time());
  c.active = m.active();
  c.image_width = static_cast<int>(m.image_width());
  c.image_height = static_cast<int>(m.image_height());
  c.k1 = fixed<9>(m.k1(), "K1");
  c.k2 = fixed<9>(m.k2(), "K2");
  c.r = fixed<9>(m.r(), "R");
  c.t_mm = fixed<3>(m.t_mm(), "T");
  c.d1.assign(m.d1().begin(), m.d1().end());
  c.d2.assign(m.d2().begin(), m.d2().end());
  c.baseline_mm = m.baseline_mm();
  c.rms_px = m.rms_px();
  c.board = {static_cast<int>(m.board().inner_cols()), static_cast<int>(m.board().inner_rows()),
             m.board().square_mm()};
  for (const auto& v : m.views())
    c.views.push_back({v.index(), v.name(), v.used(), v.rms_px(), v.reason()});
  c.calibration_yaml = m.calibration_yaml();
  c.file_path = m.file_path();
  return c;
}

}  // namespace spg::wire
