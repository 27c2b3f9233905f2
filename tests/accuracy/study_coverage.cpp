// spg-study-coverage: on the study's own data (tests/data), how often the sensed force's 95 %
// interval covers the compression-test force at the same deformation, and what a gap (object
// width) offset or a force scale would take to explain the rest (docs/accuracy.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "spg/core/sensing.hpp"
#include "spg/test/csv.hpp"
#include "spg/test/files.hpp"
#include "spg/test/study.hpp"

using namespace spg;

namespace {

SensingInput sweep(const std::string& tube, double gap_mm, double length_scale = 1.0) {
  SensingInput in;
  in.left_gap_mm = in.right_gap_mm = length_scale * gap_mm;
  const test::CsvTable t = test::read_data_csv("sensing_sweeps.csv");
  for (size_t r = 0; r < t.size(); ++r) {
    if (t.cell(r, "sample") != tube) {
      continue;
    }
    SweepSample s;
    s.pressure_kpa = t.number(r, "pressure_kpa");
    s.symmetric_deflection_mm = length_scale * t.number(r, "delta_s_mm");
    in.samples.push_back(s);
  }
  return in;
}

double median(std::vector<double> v) {
  if (v.empty()) {
    return NAN;
  }
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Row {
  int steps = 0, covered = 0;
  double median_rel = NAN, rms_rel = NAN;
  double median_ratio = NAN;  ///< compression force / sensed force
};

Row compare(const std::string& tube, double gap_mm, const GripperModel& model, int replicas = 400,
            double scale = 1.0, double length_scale = 1.0) {
  const test::Curve c = test::compression_curve(tube);
  SensingOptions o;
  o.replicas = replicas;
  const StiffnessProfile p = sense_stiffness(sweep(tube, gap_mm, length_scale), model, o);
  Row row;
  std::vector<double> rel, ratio;
  double sum2 = 0.0;
  for (const ProfileStep& s : p.steps) {
    if (!s.accepted) {
      continue;
    }
    const double ref = c.at(s.deformation_mm);
    if (!std::isfinite(ref) || !(ref > 0.0)) {
      continue;
    }
    ++row.steps;
    row.covered += std::fabs(scale * s.force_n - ref) <= scale * s.force_ci95_n;
    rel.push_back((scale * s.force_n - ref) / ref);
    ratio.push_back(ref / s.force_n);
    sum2 += rel.back() * rel.back();
  }
  row.median_rel = median(rel);
  row.median_ratio = median(ratio);
  row.rms_rel = rel.empty() ? NAN : std::sqrt(sum2 / static_cast<double>(rel.size()));
  return row;
}

}  // namespace

int main() {
  const GripperModel model{default_srt_m3064_model(), default_srt_m3064_model()};
  const test::CsvTable samples = test::read_data_csv("samples.csv");
  std::printf(
      "the study's sweeps sensed with the default model (Table 4 fit) against its compression "
      "tests\n");
  for (size_t r = 0; r < samples.size(); ++r) {
    const std::string tube = samples.cell(r, "sample");
    const double gap = samples.number(r, "gap_mm");
    const double od = samples.number(r, "measured_od_mm");
    const double designed = samples.number(r, "designed_od_mm");
    const Row base = compare(tube, gap, model);
    // The gap if the tube had its designed diameter (the rest tip distance is the same).
    const double gap_designed = gap + 0.5 * (od - designed);
    const Row designed_row = compare(tube, gap_designed, model);
    // The gap offset that centres the relative error (scan 0..1 mm, smallest rms).
    double best = 0.0, best_rms = INFINITY;
    for (double dg = -0.5; dg <= 1.2001; dg += 0.01) {
      try {
        const Row x = compare(tube, gap + dg, model, 0);
        if (x.steps >= 3 && x.rms_rel < best_rms) {
          best_rms = x.rms_rel;
          best = dg;
        }
      } catch (const std::exception&) {
      }
    }
    const Row fitted = compare(tube, gap + best, model);
    // The force scale that centres the relative error at the published gap: the median of
    // compression force over sensed force.
    const double best_s = base.median_ratio;
    const Row scaled = compare(tube, gap, model, 400, best_s);
    // Every length rescaled so that the tube has its designed width (a stereo scale error).
    const Row rescaled = compare(tube, gap, model, 400, 1.0, designed / od);
    std::printf(
        "%-6s published gap %.3f mm: %d/%d steps covered, median (sensed-ref)/ref %+.1f %%, rms "
        "%.1f %%\n"
        "       designed width 20 mm (gap %.3f mm): %d/%d covered, median %+.1f %%, rms %.1f %%\n"
        "       best gap offset %+.2f mm: %d/%d covered, median %+.1f %%, rms %.1f %%\n"
        "       force scale x%.2f (median compression / sensed): %d/%d covered, median %+.1f %%, "
        "rms %.1f %%\n",
        tube.c_str(), gap, base.covered, base.steps, 100 * base.median_rel, 100 * base.rms_rel,
        gap_designed, designed_row.covered, designed_row.steps, 100 * designed_row.median_rel,
        100 * designed_row.rms_rel, best, fitted.covered, fitted.steps, 100 * fitted.median_rel,
        100 * fitted.rms_rel, best_s, scaled.covered, scaled.steps, 100 * scaled.median_rel,
        100 * scaled.rms_rel);
    std::printf(
        "       lengths x%.3f (designed / measured width): %d/%d covered, median %+.1f %%\n",
        designed / od, rescaled.covered, rescaled.steps, 100 * rescaled.median_rel);
  }
  return 0;
}
