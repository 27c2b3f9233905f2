#pragma once
// Reads the study's CSV tables (tests/data) for the driver tests.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace spg::test {

/// Rows of a '#'-commented CSV with a header, as column name -> cell text.
inline std::vector<std::map<std::string, std::string>> read_csv(const std::string& name) {
  std::ifstream in(std::string(SPG_TEST_DATA) + "/" + name);
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> header;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ',')) cells.push_back(c);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

/// Linear interpolation in a table sorted by x; NaN outside.
inline double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty() || !(at >= x.front() && at <= x.back()))
    return std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 1; i < x.size(); ++i) {
    if (at <= x[i]) return y[i - 1] + (y[i] - y[i - 1]) * (at - x[i - 1]) / (x[i] - x[i - 1]);
  }
  return y.back();
}

}  // namespace spg::test
