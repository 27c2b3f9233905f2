#pragma once
// The security part of the daemon configuration: tls:, auth:, leases:, insecure: (config.cpp
// calls it after listen:). docs/security.md.
#include <yaml-cpp/yaml.h>

#include <string>

#include "spg/server/config.hpp"

namespace spg::server {

/// Reads the four keys into cfg and refuses plaintext on a non-loopback listen address unless
/// `insecure: true`. Throws ConfigError naming the key.
void parse_security(const YAML::Node& root, const std::string& base_dir, DaemonConfig& cfg);

}  // namespace spg::server
