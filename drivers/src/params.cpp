#include "spg/drivers/params.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "spg/core/error.hpp"

namespace spg::drivers {

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) {
    out += (out.empty() ? "" : ", ") + i;
  }
  return out;
}

[[noreturn]] void invalid(const std::string& key, const std::string& value,
                          const std::string& why) {
  throw InvalidArgument("INVALID_PARAMETER", "parameter '" + key + "' = '" + value + "': " + why);
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) {
    ++b;
  }
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) {
    --e;
  }
  return s.substr(b, e - b);
}

}  // namespace

std::string DriverParams::get_string(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

std::string DriverParams::require_string(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end() || trim(it->second).empty()) {
    throw InvalidArgument("MISSING_PARAMETER", "required parameter '" + key + "' is missing");
  }
  return it->second;
}

double DriverParams::get_double(const std::string& key, double fallback, double min,
                                double max) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    return fallback;
  }
  const std::string text = trim(it->second);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    invalid(key, it->second, "not a finite number");
  }
  if (v < min || v > max) {
    std::ostringstream s;
    s << "outside [" << min << ", " << max << "]";
    invalid(key, it->second, s.str());
  }
  return v;
}

long DriverParams::get_int(const std::string& key, long fallback, long min, long max) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    return fallback;
  }
  const std::string text = trim(it->second);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    invalid(key, it->second, "not an integer");
  }
  if (v < min || v > max) {
    invalid(key, it->second, "outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return v;
}

bool DriverParams::get_bool(const std::string& key, bool fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    return fallback;
  }
  std::string t = trim(it->second);
  std::transform(t.begin(), t.end(), t.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (t == "true" || t == "1" || t == "yes" || t == "on") {
    return true;
  }
  if (t == "false" || t == "0" || t == "no" || t == "off") {
    return false;
  }
  invalid(key, it->second, "not a boolean (true/false)");
}

std::string DriverParams::get_choice(const std::string& key, const std::string& fallback,
                                     const std::vector<std::string>& choices) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    return fallback;
  }
  std::string t = trim(it->second);
  if (std::find(choices.begin(), choices.end(), t) == choices.end()) {
    invalid(key, it->second, "expected one of: " + join(choices));
  }
  return t;
}

void DriverParams::check_known(const std::string& driver_kind,
                               const std::vector<std::string>& known) const {
  for (const auto& kv : values_) {
    if (std::find(known.begin(), known.end(), kv.first) == known.end()) {
      throw InvalidArgument("UNKNOWN_PARAMETER", "unknown parameter '" + kv.first + "' for the " +
                                                     driver_kind +
                                                     " driver; known: " + join(known));
    }
  }
}

}  // namespace spg::drivers
