#include "spg/server/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "config_security.hpp"

namespace spg::server {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxConfigBytes = 1 << 20;  // docs/daemon.md

/// The dotted name of a key; an empty key (`"": 1`) is named `""` so that every error names one.
std::string join(const std::string& prefix, const std::string& key) {
  const std::string k = key.empty() ? "\"\"" : key;
  return prefix.empty() ? k : prefix + "." + k;
}

/// A mapping key as text; a sequence or mapping as a key (`{[1]: 2}`, `? [a]`) is refused.
std::string key_of(const YAML::Node& key, const std::string& prefix) {
  if (!key.IsScalar())
    throw ConfigError(prefix.empty() ? "(document)" : prefix, "keys must be scalars");
  return key.Scalar();
}

void reject_unknown(const YAML::Node& map, const std::string& prefix,
                    const std::set<std::string>& known) {
  for (const auto& kv : map) {
    const auto key = key_of(kv.first, prefix);
    if (known.count(key) == 0) throw ConfigError(join(prefix, key), "unknown key");
  }
}

YAML::Node section(const YAML::Node& root, const std::string& key) {
  const YAML::Node node = root[key];
  if (node && !node.IsMap()) throw ConfigError(key, "must be a mapping");
  return node;
}

template <typename T>
T scalar(const YAML::Node& map, const std::string& prefix, const std::string& key, T fallback) {
  const YAML::Node node = map ? map[key] : YAML::Node();
  if (!node || node.IsNull()) return fallback;
  if (!node.IsScalar()) throw ConfigError(join(prefix, key), "must be a scalar");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(join(prefix, key),
                      "cannot read '" + node.Scalar() + "' as the expected type");
  }
}

double number(const YAML::Node& map, const std::string& prefix, const std::string& key,
              double fallback, double lo, double hi) {
  const double v = scalar<double>(map, prefix, key, fallback);
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << "must be a finite number in [" << lo << ", " << hi << "], got " << v;
    throw ConfigError(join(prefix, key), os.str());
  }
  return v;
}

std::uint32_t count(const YAML::Node& map, const std::string& prefix, const std::string& key,
                    std::uint32_t fallback, std::uint32_t lo, std::uint32_t hi) {
  const double v = number(map, prefix, key, fallback, lo, hi);
  if (v != std::floor(v)) throw ConfigError(join(prefix, key), "must be a whole number");
  return static_cast<std::uint32_t>(v);
}

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty()) return path;
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

bool is_path_key(const std::string& key) {
  auto ends = [&](const std::string& s) {
    return key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0;
  };
  return key == "recording" || key == "calibration" || ends("_path") || ends("_file");
}

void check_listen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size())
    throw ConfigError("listen", "must be HOST:PORT, got '" + listen + "'");
  const std::string port = listen.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 ||
      std::stoul(port) > 65535)
    throw ConfigError("listen", "port must be 0..65535, got '" + port + "'");
}

void parse_driver(const YAML::Node& root, const std::string& base_dir, DaemonConfig& cfg) {
  const YAML::Node driver = section(root, "driver");
  if (!driver) return;
  for (const auto& kv : driver) {
    const auto key = key_of(kv.first, "driver");
    if (!kv.second.IsScalar()) throw ConfigError("driver." + key, "must be a scalar");
    const std::string value = kv.second.Scalar();
    if (key == "kind") {
      if (value.empty()) throw ConfigError("driver.kind", "must not be empty");
      cfg.driver_kind = value;
    } else {
      cfg.driver_params[key] = is_path_key(key) ? resolve(value, base_dir) : value;
    }
  }
  if (cfg.driver_kind == "mock" && cfg.driver_params.count("object") != 0) {
    static const std::set<std::string> objects{"thin", "slim", "medium", "thick", "spring", "none"};
    if (objects.count(cfg.driver_params["object"]) == 0)
      throw ConfigError("driver.object",
                        "must be one of thin, slim, medium, thick, spring, none; got '" +
                            cfg.driver_params["object"] + "'");
  }
}

/// telemetry.security: all six files or no section; each file must be readable at start-up.
void parse_dds_security(const YAML::Node& tel, const std::string& base_dir, TelemetryConfig& t) {
  const YAML::Node sec = tel ? tel["security"] : YAML::Node();
  if (!sec || sec.IsNull()) return;
  const std::string prefix = "telemetry.security";
  if (!sec.IsMap()) throw ConfigError(prefix, "must be a mapping");
  auto& c = t.security;
  const std::pair<const char*, std::string*> files[] = {
      {"identity_ca", &c.identity_ca}, {"identity_certificate", &c.identity_certificate},
      {"private_key", &c.private_key}, {"permissions_ca", &c.permissions_ca},
      {"governance", &c.governance},   {"permissions", &c.permissions}};
  std::set<std::string> known;
  for (const auto& f : files) known.insert(f.first);
  reject_unknown(sec, prefix, known);
  for (const auto& [key, value] : files) {
    *value = resolve(scalar<std::string>(sec, prefix, key, ""), base_dir);
    if (value->empty())
      throw ConfigError(join(prefix, key), "required in secure mode (all six files)");
    if (!std::ifstream(*value))
      throw ConfigError(join(prefix, key), "cannot read '" + *value + "'");
  }
}

}  // namespace

DaemonConfig parse_config(const std::string& yaml_text, const std::string& base_dir) {
  if (yaml_text.size() > kMaxConfigBytes)
    throw ConfigError("(document)", "larger than " + std::to_string(kMaxConfigBytes) + " bytes");
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("(document)", std::string("YAML syntax error: ") + e.what());
  }
  DaemonConfig cfg;
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError("(document)", "must be a mapping of keys");
  reject_unknown(root, "",
                 {"listen", "gripper_id", "storage", "driver", "safety", "sensing", "telemetry",
                  "log", "tls", "auth", "leases", "insecure"});

  cfg.listen = scalar<std::string>(root, "", "listen", cfg.listen);
  check_listen(cfg.listen);
  cfg.gripper_id = scalar<std::string>(root, "", "gripper_id", cfg.gripper_id);
  if (cfg.gripper_id.empty()) throw ConfigError("gripper_id", "must not be empty");

  const YAML::Node storage = section(root, "storage");
  if (storage) reject_unknown(storage, "storage", {"path", "templates", "calibrations"});
  cfg.storage_path = scalar<std::string>(storage, "storage", "path", cfg.storage_path);
  if (cfg.storage_path.empty()) throw ConfigError("storage.path", "must not be empty");
  if (cfg.storage_path != ":memory:") cfg.storage_path = resolve(cfg.storage_path, base_dir);
  cfg.templates_path = resolve(scalar<std::string>(storage, "storage", "templates", ""), base_dir);
  // CalibrateCamera's files (empty: the daemon's default, "calibrations" next to the database).
  cfg.calibration_dir =
      resolve(scalar<std::string>(storage, "storage", "calibrations", ""), base_dir);

  parse_driver(root, base_dir, cfg);

  const YAML::Node safety = section(root, "safety");
  if (safety)
    reject_unknown(safety, "safety",
                   {"min_pressure_kpa", "max_pressure_kpa", "max_sweep_steps",
                    "closed_loop_max_iterations", "max_closed_loop_step_kpa"});
  auto& s = cfg.safety;
  s.min_pressure_kpa = number(safety, "safety", "min_pressure_kpa", s.min_pressure_kpa, -100, 100);
  s.max_pressure_kpa = number(safety, "safety", "max_pressure_kpa", s.max_pressure_kpa, -100, 100);
  if (s.max_pressure_kpa <= s.min_pressure_kpa)
    throw ConfigError("safety.max_pressure_kpa", "must be above safety.min_pressure_kpa");
  s.max_sweep_steps = count(safety, "safety", "max_sweep_steps", s.max_sweep_steps, 2, 1000);
  s.closed_loop_max_iterations =
      count(safety, "safety", "closed_loop_max_iterations", s.closed_loop_max_iterations, 1, 100);
  s.max_closed_loop_step_kpa =
      number(safety, "safety", "max_closed_loop_step_kpa", s.max_closed_loop_step_kpa, 0.1, 200);

  const YAML::Node sensing = section(root, "sensing");
  if (sensing)
    reject_unknown(sensing, "sensing",
                   {"settle_consecutive_reads", "settle_tolerance_kpa", "settle_timeout_ms",
                    "frames_per_step"});
  auto& d = cfg.sensing;
  d.settle_consecutive_reads =
      count(sensing, "sensing", "settle_consecutive_reads", d.settle_consecutive_reads, 1, 1000);
  d.settle_tolerance_kpa =
      number(sensing, "sensing", "settle_tolerance_kpa", d.settle_tolerance_kpa, 0.001, 50);
  d.settle_timeout_ms =
      count(sensing, "sensing", "settle_timeout_ms", d.settle_timeout_ms, 1, 3600000);
  d.frames_per_step = count(sensing, "sensing", "frames_per_step", d.frames_per_step, 1, 100);

  const YAML::Node tel = section(root, "telemetry");
  if (tel)
    reject_unknown(tel, "telemetry",
                   {"enabled", "domain_id", "config", "state_rate_hz", "ros2", "security"});
  auto& t = cfg.telemetry;
  t.enabled = scalar<bool>(tel, "telemetry", "enabled", t.enabled);
  t.domain_id = count(tel, "telemetry", "domain_id", t.domain_id, 0, 232);
  t.cyclone_config = resolve(scalar<std::string>(tel, "telemetry", "config", ""), base_dir);
  t.state_rate_hz = number(tel, "telemetry", "state_rate_hz", t.state_rate_hz, 0.1, 1000);
  t.ros2 = scalar<bool>(tel, "telemetry", "ros2", t.ros2);
  parse_dds_security(tel, base_dir, t);
  // Without a config file Cyclone DDS would pick any interface and multicast: never by default.
  if (t.enabled && t.cyclone_config.empty())
    throw ConfigError("telemetry.config",
                      "required when telemetry is enabled (deploy/cyclonedds-loopback.xml keeps "
                      "DDS on loopback)");

  const YAML::Node log = section(root, "log");
  if (log) reject_unknown(log, "log", {"level"});
  cfg.log_level = scalar<std::string>(log, "log", "level", cfg.log_level);
  static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error", "off"};
  if (levels.count(cfg.log_level) == 0)
    throw ConfigError("log.level", "must be trace, debug, info, warn, error or off");
  parse_security(root, base_dir, cfg);  // after listen: plaintext only on loopback
  return cfg;
}

DaemonConfig load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("--config", "cannot read '" + path + "'");
  std::string text(kMaxConfigBytes + 1, '\0');  // one byte over: parse_config refuses it
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  return parse_config(text, parent.string());
}

}  // namespace spg::server
