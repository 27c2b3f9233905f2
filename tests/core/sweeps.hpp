#pragma once
// The study's sensing sweeps and samples as SensingInput (test helper).
#include <map>
#include <string>

#include "spg/core/sensing.hpp"
#include "test_data.hpp"

namespace spg::test {

inline const std::vector<std::string>& sample_names() {
  static const std::vector<std::string> n = {"thin", "slim", "medium", "thick"};
  return n;
}

/// Published sweep of one sample (symmetric deflection) with its published gap G.
inline SensingInput published_sweep(const std::string& sample) {
  SensingInput in;
  const CsvTable samples = read_data_csv("samples.csv");
  const size_t row = samples.find_row("sample", sample);
  in.left_gap_mm = in.right_gap_mm = samples.number(row, "gap_mm");
  in.object_width_mm = samples.number(row, "measured_od_mm");
  const CsvTable sweeps = read_data_csv("sensing_sweeps.csv");
  for (size_t r = 0; r < sweeps.size(); ++r) {
    if (sweeps.cell(r, "sample") != sample) {
      continue;
    }
    SweepSample s;
    s.pressure_kpa = sweeps.number(r, "pressure_kpa");
    s.symmetric_deflection_mm = sweeps.number(r, "delta_s_mm");
    in.samples.push_back(s);
  }
  return in;
}

inline GripperModel symmetric(const SpaModel& m) { return {m, m}; }

}  // namespace spg::test
