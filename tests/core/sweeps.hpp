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
  for (const auto& r : csv_rows("samples.csv")) {
    if (r.at(0) == sample) {
      in.left_gap_mm = in.right_gap_mm = std::stod(r.at(4));
      in.object_width_mm = std::stod(r.at(3));
    }
  }
  for (const auto& r : csv_rows("sensing_sweeps.csv")) {
    if (r.at(0) != sample) continue;
    SweepSample s;
    s.pressure_kpa = std::stod(r.at(1));
    s.symmetric_deflection_mm = std::stod(r.at(3));
    in.samples.push_back(s);
  }
  return in;
}

inline GripperModel symmetric(const SpaModel& m) { return {m, m}; }

}  // namespace spg::test
