#include "progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace spg::ctl {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

ProgressMode progress_mode(const std::string& value, bool stderr_is_tty, bool json) {
  if (value == "none") return ProgressMode::kNone;
  if (value == "lines") return ProgressMode::kLines;
  if (value == "bar") return ProgressMode::kBar;
  if (value != "auto") throw std::invalid_argument("--progress: auto, bar, lines or none");
  if (json) return ProgressMode::kNone;
  return stderr_is_tty ? ProgressMode::kBar : ProgressMode::kLines;
}

std::string progress_bar(unsigned step, unsigned steps, int width) {
  const unsigned shown = steps == 0 ? 0 : std::min(step, steps);
  const int filled = steps == 0 ? 0 : static_cast<int>(std::lround(1.0 * width * shown / steps));
  std::string bar = "[" + std::string(static_cast<size_t>(filled), '#') +
                    std::string(static_cast<size_t>(width - filled), '.') + "] ";
  const std::string count = std::to_string(shown) + "/" + std::to_string(steps);
  const std::string total = std::to_string(steps);
  return bar + std::string(2 * total.size() + 1 - count.size(), ' ') + count;
}

std::string progress_line(const v1::OperationProgress& p) {
  std::string line = p.operation() + " " + p.operation_id() + " step " + std::to_string(p.step()) +
                     "/" + std::to_string(p.steps()) + " " + p.phase() + " " +
                     fixed(p.pressure_kpa(), 1) + " kPa";
  if (std::isfinite(p.deflection_mm()))
    line += " deflection " + fixed(p.deflection_mm(), 3) + " mm";
  if (std::isfinite(p.force_n())) line += " force " + fixed(p.force_n(), 3) + " N";
  return line;
}

void ProgressView::show(const v1::OperationProgress& p) {
  if (mode_ == ProgressMode::kLines) {
    err_ << progress_line(p) << '\n' << std::flush;
  } else if (mode_ == ProgressMode::kBar) {
    // Carriage return and erase-line: the bar is redrawn in place.
    err_ << "\r\033[K" << progress_bar(p.step(), p.steps()) << ' ' << p.operation() << ' '
         << p.phase() << ' ' << fixed(p.pressure_kpa(), 1) << " kPa" << std::flush;
    drawn_ = true;
  }
}

void ProgressView::finish() {
  if (drawn_) err_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

}  // namespace spg::ctl
