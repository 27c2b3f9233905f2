#pragma once
// Per-driver parameters: string keys to string values, as the daemon's YAML configuration gives
// them (the daemon converts its YAML node into this; drivers never see YAML). Typed getters throw
// spg::InvalidArgument naming the key: "INVALID_PARAMETER" (unparsable or out of range),
// "MISSING_PARAMETER" (required and absent), "UNKNOWN_PARAMETER" (check_known).
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

namespace spg::drivers {

class DriverParams {
 public:
  DriverParams() = default;
  DriverParams(std::initializer_list<std::pair<const std::string, std::string>> values)
      : values_(values) {}

  void set(const std::string& key, std::string value) { values_[key] = std::move(value); }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::map<std::string, std::string>& values() const noexcept { return values_; }

  std::string get_string(const std::string& key, const std::string& fallback) const;
  std::string require_string(const std::string& key) const;
  /// Finite number; optional bounds checked ("INVALID_PARAMETER" naming key, value and range).
  double get_double(const std::string& key, double fallback, double min = -1e300,
                    double max = 1e300) const;
  long get_int(const std::string& key, long fallback, long min = -(1L << 62),
               long max = 1L << 62) const;
  /// true/false/1/0/yes/no/on/off.
  bool get_bool(const std::string& key, bool fallback) const;
  /// One of `choices`.
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& choices) const;

  /// Throws InvalidArgument("UNKNOWN_PARAMETER") naming the first unknown key and the known ones.
  void check_known(const std::string& driver_kind, const std::vector<std::string>& known) const;

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace spg::drivers
