#pragma once
// spgd configuration: parsed from YAML, validated, with every default documented in docs/daemon.md.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "spg/domain/settings.hpp"

namespace spg::server {

/// A configuration that cannot be used. key() names the YAML key at fault ("storage.path").
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& message)
      : std::runtime_error(key + ": " + message), key_(std::move(key)) {}
  const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

using domain::SafetyLimits;
using domain::SensingDefaults;

/// telemetry.security: DDS Security keystore files, resolved (docs/security-dds.md).
struct DdsSecurityConfig {
  std::string identity_ca, identity_certificate, private_key;
  std::string permissions_ca, governance, permissions;
  bool enabled() const noexcept { return !identity_ca.empty(); }  ///< all six set, or none
};

struct TelemetryConfig {
  bool enabled = false;
  std::uint32_t domain_id = 0;
  std::string cyclone_config;  ///< path of the Cyclone DDS XML config, resolved
  double state_rate_hz = 100.0;
  bool ros2 = false;           ///< also the ROS 2-shaped topics (docs/ros2.md)
  DdsSecurityConfig security;  ///< telemetry.security; none: unsecured DDS
};

/// gRPC transport security (docs/security.md). cert empty: plaintext, allowed only on loopback
/// unless `insecure: true`.
struct TlsConfig {
  std::string cert;       ///< server certificate chain (PEM), resolved
  std::string key;        ///< its private key (PEM), resolved
  std::string client_ca;  ///< CA of client certificates (PEM): verify client certificates
  bool require_client_cert = false;  ///< mutual TLS: refuse a handshake without one
  bool enabled() const noexcept { return !cert.empty(); }
};

/// Identities and roles (docs/security.md).
struct AuthConfig {
  std::string token_file;  ///< NAME ROLE sha256:HEX lines, resolved; empty: no tokens
  std::map<std::string, std::string> identities;  ///< certificate CN/SAN -> role
  /// Role of a caller without identity; empty: "admin" when no token file and no client_ca are
  /// configured (the loopback Quick start), else "none".
  std::string anonymous_role;
};

struct LeaseConfig {
  bool enabled = false;
  double timeout_s = 10.0;  ///< a lease not retained within this expires
};

struct DaemonConfig {
  std::string listen = "127.0.0.1:50051";
  std::string gripper_id = "spg-1";
  std::string storage_path = "spgd.db";  ///< SQLite file, resolved
  std::string driver_kind = "mock";
  /// Every scalar under `driver:` except `kind`, as strings; paths ending in keys named
  /// "recording", "calibration" or "*_path"/"*_file" are resolved against the config's folder.
  std::map<std::string, std::string> driver_params;
  SafetyLimits safety;
  SensingDefaults sensing;
  TelemetryConfig telemetry;
  std::string log_level = "info";
  /// Optional compression-test table imported as templates on first start (empty: built-in).
  std::string templates_path;
  /// Folder of CalibrateCamera's calibration files (storage.calibrations). Empty: the folder
  /// "calibrations" next to the database (none for an in-memory database: no files).
  std::string calibration_dir;
  TlsConfig tls;
  AuthConfig auth;
  LeaseConfig leases;
  /// Plaintext on a non-loopback address, explicitly accepted (logged loudly at start).
  bool insecure = false;
};

/// True for 127.0.0.0/8, ::1 and localhost (the host part of a HOST:PORT listen address).
bool is_loopback_listen(const std::string& listen);

/// Parses YAML text. Relative paths are resolved against base_dir. Throws ConfigError.
DaemonConfig parse_config(const std::string& yaml_text, const std::string& base_dir = ".");
/// Reads and parses a file (relative paths against its folder). Throws ConfigError.
DaemonConfig load_config(const std::string& path);

}  // namespace spg::server
