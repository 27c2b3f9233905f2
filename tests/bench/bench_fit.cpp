// spg-bench-fit [--quick] [--points N]: FitSPAModel's work on a calibration table of N points
// (default 40000; 11 pressures, deflections 0..10 mm, noisy linear forces), as the daemon does
// it: parse the CSV text (parse_calibration_csv) and fit (fit_spa_model: validation, canonical
// order, duplicates, outlier rejection, confidence intervals). Baseline in the same invocation:
// parse the same text with strtod, sort by pressure, closed-form least squares per pressure.
// Runs alternate; figures are medians; the ratio is spg / baseline.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "spg/core/spa_model.hpp"

namespace {

using namespace spg::bench;

std::string make_table(int n) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> defl(0.0, 10.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::string csv = "delta_s_mm,pressure_kpa,force_n\n";
  char line[96];
  for (int i = 0; i < n; ++i) {
    const double p = 10.0 * (i % 11), d = defl(rng);
    const double f = std::max(0.001, 0.05 + 0.004 * p - (0.02 + 0.0003 * p) * d + noise(rng));
    std::snprintf(line, sizeof line, "%.4f,%.1f,%.5f\n", d, p, f);
    csv += line;
  }
  return csv;
}

struct Line {
  double p, a, b;
};

/// The baseline: strtod, sort, closed-form LSQ per pressure.
std::vector<Line> baseline(const std::string& csv) {
  struct Pt {
    double d, p, f;
  };
  std::vector<Pt> pts;
  const char* s = csv.c_str() + csv.find('\n') + 1;
  char* end = nullptr;
  while (*s) {
    Pt q{};
    q.d = std::strtod(s, &end);
    q.p = std::strtod(end + 1, &end);
    q.f = std::strtod(end + 1, &end);
    pts.push_back(q);
    s = *end ? end + 1 : end;
  }
  std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.p < b.p; });
  std::vector<Line> lines;
  for (std::size_t i = 0; i < pts.size();) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    std::size_t j = i;
    for (; j < pts.size() && pts[j].p == pts[i].p; ++j) {
      sx += pts[j].d, sy += pts[j].f, sxx += pts[j].d * pts[j].d, sxy += pts[j].d * pts[j].f;
      n += 1;
    }
    const double a = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    lines.push_back({pts[i].p, a, (sy - a * sx) / n});
    i = j;
  }
  return lines;
}

}  // namespace

int main(int argc, char** argv) {
  const CommonArgs args = parse_common(argc, argv);
  int points = 40000;
  for (std::size_t i = 0; i + 1 < args.rest.size(); ++i)
    if (args.rest[i] == "--points") points = std::atoi(args.rest[i + 1].c_str());
  const int runs = args.quick ? 1 : 11;
  const std::string csv = make_table(points);
  Table t;
  std::vector<double> spg_ms, base_ms;
  std::size_t lines = 0, base_lines = 0;
  for (int r = 0; r < runs; ++r) {
    auto a = Clock::now();
    const auto parsed = spg::parse_calibration_csv(csv);
    const spg::FitResult fit = spg::fit_spa_model(parsed);
    spg_ms.push_back(us_between(a, Clock::now()) * 1e-3);
    lines = fit.model.lines().size();
    a = Clock::now();
    base_lines = baseline(csv).size();
    base_ms.push_back(us_between(a, Clock::now()) * 1e-3);
  }
  if (lines != 11 || base_lines != 11) t.fail(fmt("lines: %zu and %zu, not 11", lines, base_lines));
  t.row(fmt("FitSPAModel parse + fit, %d points", points), fmt("%.1f ms", median(spg_ms)),
        fmt("sort + closed-form LSQ %.1f ms", median(base_ms)), median(spg_ms) / median(base_ms),
        "<= 3x");
  t.print();
  return t.exit_code();
}
