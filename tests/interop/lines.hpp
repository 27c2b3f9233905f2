#pragma once
// The JSON lines the interop tests read (spg-telemetry --json and spg-fastdds-sub print the same
// flat form): one field of a line, one subscriber's lines of a topic and gripper, a scratch folder.
#include <stdlib.h>

#include <string>
#include <vector>

#include "process.hpp"

namespace spg::interop {

inline std::string json_str(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":\"";
  const size_t at = line.find(k);
  if (at == std::string::npos) return {};
  return line.substr(at + k.size(), line.find('"', at + k.size()) - at - k.size());
}

inline long long json_int(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = line.find(k);
  return at == std::string::npos ? -1 : std::atoll(line.c_str() + at + k.size());
}

/// 1 true, 0 false, -1 absent.
inline int json_bool(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = line.find(k);
  if (at == std::string::npos) return -1;
  return line.compare(at + k.size(), 4, "true") == 0 ? 1 : 0;
}

/// One subscriber's lines of gripper `id` on `topic`, in arrival order.
inline std::vector<std::string> lines_of(const std::string& path, const std::string& topic,
                                         const std::string& id) {
  std::vector<std::string> out;
  for (const auto& l : read_lines(path))
    if (json_str(l, "topic") == topic && json_str(l, "gripper_id") == id) out.push_back(l);
  return out;
}

inline std::string scratch_dir() {
  std::string templ = std::string(SPG_INTEROP_SCRATCH) + "/fastdds-XXXXXX";
  return mkdtemp(templ.data()) != nullptr ? templ : std::string();
}

}  // namespace spg::interop
