#pragma once
// Test-side helpers: read the study's data (tests may do I/O; core may not).
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "spg/core/spa_model.hpp"

namespace spg::test {

inline std::string read_data(const std::string& name) {
  const std::string path = std::string(SPG_TEST_DATA) + "/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Rows of a CSV file as string fields, '#' comments and the header skipped.
inline std::vector<std::vector<std::string>> csv_rows(const std::string& name) {
  std::istringstream in(read_data(name));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

/// The study's published lines (Table 5) as a model without bounds.
inline SpaModel published_model() {
  std::vector<SpaLine> lines;
  for (const auto& r : csv_rows("spa_model_published_fit.csv")) {
    SpaLine l;
    l.pressure_kpa = std::stod(r.at(0));
    l.slope_n_per_mm = std::stod(r.at(1));
    l.intercept_n = std::stod(r.at(2));
    lines.push_back(l);
  }
  return SpaModel(lines, "published Table 5");
}

}  // namespace spg::test
