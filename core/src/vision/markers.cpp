#include "spg/vision/markers.hpp"

namespace spg::vision {

TipMarker default_left_marker() {
  TipMarker m;
  m.id = 0;
  m.offset_mm = {-7.5, -8.5, 0.0};
  return m;
}

TipMarker default_right_marker() {
  TipMarker m;
  m.id = 1;
  m.offset_mm = {7.5, -8.5, 0.0};
  return m;
}

}  // namespace spg::vision
