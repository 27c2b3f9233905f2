// SpaModel: validation, evaluation over (deflection, pressure), inverses, text format.
#include "spg/core/spa_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "spg/core/error.hpp"
#include "spg/core/stats.hpp"
#include "text_util.hpp"

namespace spg {
namespace {

std::string num(double v) { return detail::format_brief(v); }

void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) {
    throw InvalidArgument("NON_FINITE", std::string(what) + " must be finite, got " + num(v));
  }
}

void require_model(const SpaModel& m) {
  if (m.empty()) {
    throw FailedPrecondition("NO_MODEL", "the SPA model has no calibrated lines");
  }
}

void check_deflection(double deflection_mm) {
  require_finite(deflection_mm, "deflection_mm");
  if (deflection_mm < 0.0 || deflection_mm > SpaModel::kMaxDeflectionMm) {
    throw OutOfRange("DEFLECTION_OUT_OF_RANGE",
                     "deflection " + num(deflection_mm) + " mm is outside the model's 0..10 mm",
                     0.0, SpaModel::kMaxDeflectionMm);
  }
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }

/// The name as the text format keeps it: control characters (CR, LF, tab, ...) as spaces, no
/// spaces at either end. Applied on writing and on reading, so text -> model -> text is stable.
std::string clean_name(std::string name) {
  for (char& c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      c = ' ';
    }
  }
  const auto first = name.find_first_not_of(' ');
  if (first == std::string::npos) {
    return {};
  }
  return name.substr(first, name.find_last_not_of(' ') - first + 1);
}

constexpr std::size_t kMaxModelLines = 1000;  // limits of the text: docs/model.md
const char* kMagic = "# spg-spa-model v1";
const char* kCalibratedKey = "calibrated_deflection_mm:";
const char* kHeader =
    "pressure_kpa,slope_n_per_mm,intercept_n,slope_ci95_n_per_mm,intercept_ci95_n,rmse_n,"
    "points_used,mean_deflection_mm";

}  // namespace

SpaModel::SpaModel(std::vector<SpaLine> lines, std::string name)
    : lines_(std::move(lines)), name_(std::move(name)) {
  if (lines_.empty()) {
    throw InvalidArgument("EMPTY_MODEL", "an SPA model needs at least one line");
  }
  for (const auto& l : lines_) {
    const double vals[] = {l.pressure_kpa,        l.slope_n_per_mm,   l.intercept_n,
                           l.slope_ci95_n_per_mm, l.intercept_ci95_n, l.rmse_n,
                           l.mean_deflection_mm};
    for (double v : vals) {
      if (!std::isfinite(v)) {
        throw InvalidArgument("NON_FINITE",
                              "SPA line at " + num(l.pressure_kpa) + " kPa has a non-finite field");
      }
    }
    if (l.pressure_kpa < 0.0) {
      throw InvalidArgument("NEGATIVE_PRESSURE",
                            "SPA line pressure " + num(l.pressure_kpa) + " kPa is negative");
    }
    if (l.slope_ci95_n_per_mm < 0.0 || l.intercept_ci95_n < 0.0 || l.rmse_n < 0.0 ||
        l.points_used < 0) {
      throw InvalidArgument("NEGATIVE_BOUND", "SPA line at " + num(l.pressure_kpa) +
                                                  " kPa has a negative bound, RMSE or count");
    }
  }
  std::sort(lines_.begin(), lines_.end(),
            [](const SpaLine& a, const SpaLine& b) { return a.pressure_kpa < b.pressure_kpa; });
  for (std::size_t i = 1; i < lines_.size(); ++i) {
    if (lines_[i].pressure_kpa == lines_[i - 1].pressure_kpa) {
      throw InvalidArgument("DUPLICATE_PRESSURE",
                            "two SPA lines at " + num(lines_[i].pressure_kpa) + " kPa");
    }
  }
}

double SpaModel::min_pressure_kpa() const {
  require_model(*this);
  return lines_.front().pressure_kpa;
}

double SpaModel::max_pressure_kpa() const {
  require_model(*this);
  return lines_.back().pressure_kpa;
}

SpaLine SpaModel::line_at(double pressure_kpa) const {
  require_model(*this);
  require_finite(pressure_kpa, "pressure_kpa");
  const double lo = min_pressure_kpa();
  const double hi = max_pressure_kpa();
  if (pressure_kpa < lo || pressure_kpa > hi) {
    throw OutOfRange("PRESSURE_OUT_OF_RANGE",
                     "pressure " + num(pressure_kpa) + " kPa is outside the calibrated " + num(lo) +
                         ".." + num(hi) + " kPa",
                     lo, hi);
  }
  auto it = std::lower_bound(lines_.begin(), lines_.end(), pressure_kpa,
                             [](const SpaLine& l, double p) { return l.pressure_kpa < p; });
  if (it->pressure_kpa == pressure_kpa) {
    return *it;
  }
  const SpaLine& b = *it;
  const SpaLine& a = *(it - 1);
  const double t = (pressure_kpa - a.pressure_kpa) / (b.pressure_kpa - a.pressure_kpa);
  SpaLine out;
  out.pressure_kpa = pressure_kpa;
  out.slope_n_per_mm = lerp(a.slope_n_per_mm, b.slope_n_per_mm, t);
  out.intercept_n = lerp(a.intercept_n, b.intercept_n, t);
  out.slope_ci95_n_per_mm = lerp(a.slope_ci95_n_per_mm, b.slope_ci95_n_per_mm, t);
  out.intercept_ci95_n = lerp(a.intercept_ci95_n, b.intercept_ci95_n, t);
  out.rmse_n = lerp(a.rmse_n, b.rmse_n, t);
  out.points_used = std::min(a.points_used, b.points_used);
  out.mean_deflection_mm = lerp(a.mean_deflection_mm, b.mean_deflection_mm, t);
  return out;
}

double SpaModel::force_n(double deflection_mm, double pressure_kpa) const {
  check_deflection(deflection_mm);
  const SpaLine l = line_at(pressure_kpa);
  return l.slope_n_per_mm * deflection_mm + l.intercept_n;
}

double SpaModel::extrapolated_force_n(double deflection_mm, double pressure_kpa) const {
  require_finite(deflection_mm, "deflection_mm");
  if (deflection_mm < 0.0) {
    throw InvalidArgument("NEGATIVE_DEFLECTION",
                          "deflection " + num(deflection_mm) + " mm is negative");
  }
  const SpaLine l = line_at(pressure_kpa);
  return l.slope_n_per_mm * deflection_mm + l.intercept_n;
}

void SpaModel::set_calibrated_deflection_mm(double value) {
  if (!std::isfinite(value) || !(value > 0.0) || value > kMaxDeflectionMm) {
    throw InvalidArgument("INVALID_CALIBRATED_RANGE",
                          "calibrated deflection " + num(value) + " mm must be in (0, 10] mm");
  }
  calibrated_deflection_mm_ = value;
}

double SpaModel::force_ci95_n(double deflection_mm, double pressure_kpa) const {
  check_deflection(deflection_mm);
  const SpaLine l = line_at(pressure_kpa);
  // ci_b^2 = c^2 (1/n + xbar^2/Sxx), ci_a^2 = c^2 / Sxx with c = t * s, so the band of the mean
  // line at x is c * sqrt(1/n + (x - xbar)^2 / Sxx)
  //          = sqrt(ci_b^2 + ci_a^2 ((x - xbar)^2 - xbar^2)).
  const double xbar = l.mean_deflection_mm;
  const double dx = deflection_mm - xbar;
  const double ca2 = l.slope_ci95_n_per_mm * l.slope_ci95_n_per_mm;
  const double v = l.intercept_ci95_n * l.intercept_ci95_n + ca2 * (dx * dx - xbar * xbar);
  return std::sqrt(std::max(v, 0.0));
}

double SpaModel::force_pi95_n(double deflection_mm, double pressure_kpa) const {
  const double band = force_ci95_n(deflection_mm, pressure_kpa);
  const SpaLine l = line_at(pressure_kpa);
  if (l.points_used < 3 || !(l.rmse_n > 0.0)) return band;
  const double n = l.points_used;
  const double ts = student_t_quantile(0.975, n - 2.0) * l.rmse_n * std::sqrt(n / (n - 2.0));
  return std::sqrt(band * band + ts * ts);
}

double SpaModel::deflection_mm(double force_n, double pressure_kpa) const {
  require_finite(force_n, "force_n");
  const SpaLine l = line_at(pressure_kpa);
  const double f0 = l.intercept_n;
  const double f10 = l.intercept_n + l.slope_n_per_mm * kMaxDeflectionMm;
  const double lo = std::min(f0, f10);
  const double hi = std::max(f0, f10);
  if (l.slope_n_per_mm == 0.0 || force_n < lo || force_n > hi) {
    throw OutOfRange("FORCE_OUT_OF_RANGE",
                     "force " + num(force_n) + " N is not reached over 0..10 mm at " +
                         num(pressure_kpa) + " kPa (reachable " + num(lo) + ".." + num(hi) + " N)",
                     lo, hi);
  }
  const double d = (force_n - l.intercept_n) / l.slope_n_per_mm;
  return std::clamp(d, 0.0, kMaxDeflectionMm);
}

double SpaModel::pressure_kpa(double deflection_mm, double force_n) const {
  require_model(*this);
  check_deflection(deflection_mm);
  require_finite(force_n, "force_n");
  // Within a calibration interval a and b are linear in pressure, so F(d, P) is linear in P:
  // solve segment by segment and return the lowest pressure that delivers the force.
  std::vector<double> f(lines_.size());
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    f[i] = lines_[i].slope_n_per_mm * deflection_mm + lines_[i].intercept_n;
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i] == force_n) {
      return lines_[i].pressure_kpa;
    }
    if (i + 1 < f.size() && (force_n - f[i]) * (force_n - f[i + 1]) < 0.0) {
      const double t = (force_n - f[i]) / (f[i + 1] - f[i]);
      return lerp(lines_[i].pressure_kpa, lines_[i + 1].pressure_kpa, t);
    }
  }
  const auto [mn, mx] = std::minmax_element(f.begin(), f.end());
  throw OutOfRange("FORCE_OUT_OF_RANGE",
                   "force " + num(force_n) + " N at " + num(deflection_mm) +
                       " mm is not reached by any calibrated pressure (reachable " + num(*mn) +
                       ".." + num(*mx) + " N)",
                   *mn, *mx);
}

double SpaModel::free_deflection_mm(double pressure_kpa) const {
  const SpaLine l = line_at(pressure_kpa);
  if (l.intercept_n <= 0.0) {
    return 0.0;
  }
  if (l.slope_n_per_mm >= 0.0) {
    return kMaxDeflectionMm;
  }
  return std::clamp(-l.intercept_n / l.slope_n_per_mm, 0.0, kMaxDeflectionMm);
}

std::string SpaModel::to_text() const {
  std::ostringstream out;
  out << kMagic << "\n"
      << "name: " << clean_name(name_) << "\n";
  if (calibrated_deflection_mm_ < kMaxDeflectionMm) {
    out << kCalibratedKey << ' ' << detail::format_number(calibrated_deflection_mm_) << "\n";
  }
  out << kHeader << "\n";
  for (const auto& l : lines_) {
    out << detail::format_number(l.pressure_kpa) << ',' << detail::format_number(l.slope_n_per_mm)
        << ',' << detail::format_number(l.intercept_n) << ','
        << detail::format_number(l.slope_ci95_n_per_mm) << ','
        << detail::format_number(l.intercept_ci95_n) << ',' << detail::format_number(l.rmse_n)
        << ',' << l.points_used << ',' << detail::format_number(l.mean_deflection_mm) << "\n";
  }
  return out.str();
}

SpaModel SpaModel::from_text(const std::string& text) {
  // The magic line is a comment for the CSV reader, so look for it in the raw text first.
  const auto first_nl = text.find('\n');
  std::string first = text.substr(0, first_nl);
  if (!first.empty() && first.back() == '\r') {
    first.pop_back();
  }
  if (first != kMagic) {
    throw InvalidArgument("BAD_MODEL_TEXT",
                          std::string("line 1: expected '") + kMagic + "', got '" + first + "'");
  }
  const auto lines = detail::content_lines(text, "the model text");
  std::size_t i = 0;
  std::string name;
  if (i < lines.size() && lines[i].text.rfind("name:", 0) == 0) {
    name = clean_name(lines[i].text.substr(5));
    ++i;
  }
  double calibrated = kMaxDeflectionMm;
  const std::string key = kCalibratedKey;
  if (i < lines.size() && lines[i].text.rfind(key, 0) == 0) {
    calibrated = detail::parse_number(clean_name(lines[i].text.substr(key.size())), lines[i].number,
                                      "calibrated_deflection_mm");
    if (!(calibrated > 0.0) || calibrated > kMaxDeflectionMm) {
      throw InvalidArgument("BAD_MODEL_TEXT", "line " + std::to_string(lines[i].number) +
                                                  ": calibrated_deflection_mm must be in (0, 10]");
    }
    ++i;
  }
  if (i >= lines.size() || lines[i].text != kHeader) {
    const int n = i < lines.size() ? lines[i].number : 0;
    throw InvalidArgument("BAD_MODEL_TEXT",
                          "line " + std::to_string(n) + ": expected header '" + kHeader + "'");
  }
  ++i;
  detail::check_count(lines.size() - i, kMaxModelLines, "the model text", "pressure lines");
  std::vector<SpaLine> out;
  for (; i < lines.size(); ++i) {
    const auto& tl = lines[i];
    const auto f = detail::split_fields(tl.text);
    if (f.size() != 8) {
      throw InvalidArgument("BAD_MODEL_TEXT", "line " + std::to_string(tl.number) +
                                                  ": expected 8 fields, got " +
                                                  std::to_string(f.size()));
    }
    SpaLine l;
    l.pressure_kpa = detail::parse_number(f[0], tl.number, "pressure_kpa");
    l.slope_n_per_mm = detail::parse_number(f[1], tl.number, "slope_n_per_mm");
    l.intercept_n = detail::parse_number(f[2], tl.number, "intercept_n");
    l.slope_ci95_n_per_mm = detail::parse_number(f[3], tl.number, "slope_ci95_n_per_mm");
    l.intercept_ci95_n = detail::parse_number(f[4], tl.number, "intercept_ci95_n");
    l.rmse_n = detail::parse_number(f[5], tl.number, "rmse_n");
    const double n = detail::parse_number(f[6], tl.number, "points_used");
    if (n < 0 || n != std::floor(n) || n > 1e9) {
      throw InvalidArgument("BAD_MODEL_TEXT", "line " + std::to_string(tl.number) +
                                                  ": points_used must be a count, got " + f[6]);
    }
    l.points_used = static_cast<int>(n);
    l.mean_deflection_mm = detail::parse_number(f[7], tl.number, "mean_deflection_mm");
    for (const auto& prev : out) {
      if (prev.pressure_kpa == l.pressure_kpa) {
        throw InvalidArgument("DUPLICATE_PRESSURE", "line " + std::to_string(tl.number) +
                                                        ": second line at " + f[0] + " kPa");
      }
    }
    try {
      SpaModel check({l});
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(e.reason(), "line " + std::to_string(tl.number) + ": " + e.what());
    }
    out.push_back(l);
  }
  try {
    SpaModel model(std::move(out), std::move(name));
    model.calibrated_deflection_mm_ = calibrated;
    return model;
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(e.reason(), std::string("model text: ") + e.what());
  }
}

SpaModel mean_model(const SpaModel& a, const SpaModel& b) {
  require_model(a);
  require_model(b);
  const double lo = std::max(a.min_pressure_kpa(), b.min_pressure_kpa());
  const double hi = std::min(a.max_pressure_kpa(), b.max_pressure_kpa());
  if (lo > hi) {
    throw InvalidArgument("NO_COMMON_PRESSURE",
                          "the models' pressure ranges " + num(a.min_pressure_kpa()) + ".." +
                              num(a.max_pressure_kpa()) + " and " + num(b.min_pressure_kpa()) +
                              ".." + num(b.max_pressure_kpa()) + " kPa do not overlap");
  }
  std::vector<double> pressures;
  for (const SpaModel* m : {&a, &b}) {
    for (const SpaLine& l : m->lines()) {
      if (l.pressure_kpa >= lo && l.pressure_kpa <= hi) pressures.push_back(l.pressure_kpa);
    }
  }
  std::sort(pressures.begin(), pressures.end());
  pressures.erase(std::unique(pressures.begin(), pressures.end()), pressures.end());
  std::vector<SpaLine> lines;
  lines.reserve(pressures.size());
  for (double p : pressures) {
    const SpaLine x = a.line_at(p);
    const SpaLine y = b.line_at(p);
    SpaLine m;
    m.pressure_kpa = p;
    m.slope_n_per_mm = 0.5 * (x.slope_n_per_mm + y.slope_n_per_mm);
    m.intercept_n = 0.5 * (x.intercept_n + y.intercept_n);
    m.slope_ci95_n_per_mm = 0.5 * (x.slope_ci95_n_per_mm + y.slope_ci95_n_per_mm);
    m.intercept_ci95_n = 0.5 * (x.intercept_ci95_n + y.intercept_ci95_n);
    m.rmse_n = 0.5 * (x.rmse_n + y.rmse_n);
    m.points_used = std::min(x.points_used, y.points_used);
    m.mean_deflection_mm = 0.5 * (x.mean_deflection_mm + y.mean_deflection_mm);
    lines.push_back(m);
  }
  SpaModel out(std::move(lines), a.name() == b.name() ? a.name() : a.name() + " + " + b.name());
  out.set_calibrated_deflection_mm(
      std::min(a.calibrated_deflection_mm(), b.calibrated_deflection_mm()));
  return out;
}

}  // namespace spg
