#pragma once
// Small private helpers shared by the drivers.
#include <fstream>
#include <sstream>
#include <string>

namespace spg::drivers {

/// Reads a whole file; false if it cannot be opened.
inline bool read_text_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return true;
}

inline std::string format_double(double v, int precision = 6) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace spg::drivers
