#include "config_security.hpp"

#include <filesystem>
#include <set>

#include "spg/access/roles.hpp"

namespace spg::server {
namespace {

namespace fs = std::filesystem;

YAML::Node mapping(const YAML::Node& root, const std::string& key,
                   const std::set<std::string>& known) {
  const YAML::Node node = root[key];
  if (!node || node.IsNull()) return {};
  if (!node.IsMap()) throw ConfigError(key, "must be a mapping");
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) throw ConfigError(key, "keys must be scalars");
    if (known.count(kv.first.Scalar()) == 0)
      throw ConfigError(key + "." + kv.first.Scalar(), "unknown key");
  }
  return node;
}

template <typename T>
T value(const YAML::Node& map, const std::string& name, const std::string& key, T fallback) {
  const YAML::Node node = map ? map[key] : YAML::Node();
  if (!node || node.IsNull()) return fallback;
  if (!node.IsScalar()) throw ConfigError(name, "must be a scalar");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(name, "cannot read '" + node.Scalar() + "' as the expected type");
  }
}

std::string path(const YAML::Node& map, const std::string& section, const std::string& key,
                 const std::string& base_dir) {
  const auto p = value<std::string>(map, section + "." + key, key, "");
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

void check_role(const std::string& key, const std::string& role, bool none_allowed) {
  const auto r = access::parse_role(role);
  if (!r || (!none_allowed && *r == access::Role::kNone))
    throw ConfigError(key, std::string("must be observer, operator, admin") +
                               (none_allowed ? " or none" : "") + "; got '" + role + "'");
}

}  // namespace

bool is_loopback_listen(const std::string& listen) {
  std::string host = listen.substr(0, listen.rfind(':'));
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  if (host == "localhost" || host == "::1") return true;
  // 127.0.0.0/8, written as a dotted quad of numbers only
  if (host.compare(0, 4, "127.") != 0) return false;
  int dots = 0;
  for (char c : host) {
    if (c == '.')
      ++dots;
    else if (c < '0' || c > '9')
      return false;
  }
  return dots == 3;
}

void parse_security(const YAML::Node& root, const std::string& base_dir, DaemonConfig& cfg) {
  const YAML::Node tls = mapping(root, "tls", {"cert", "key", "client_ca", "require_client_cert"});
  auto& t = cfg.tls;
  t.cert = path(tls, "tls", "cert", base_dir);
  t.key = path(tls, "tls", "key", base_dir);
  t.client_ca = path(tls, "tls", "client_ca", base_dir);
  t.require_client_cert = value<bool>(tls, "tls.require_client_cert", "require_client_cert", false);
  if (t.cert.empty() != t.key.empty())
    throw ConfigError(t.cert.empty() ? "tls.cert" : "tls.key",
                      "tls.cert and tls.key go together (the server certificate and its key)");
  if (!t.client_ca.empty() && t.cert.empty())
    throw ConfigError("tls.client_ca",
                      "needs tls.cert and tls.key (client certificates are "
                      "verified only over TLS)");
  if (t.require_client_cert && t.client_ca.empty())
    throw ConfigError("tls.require_client_cert", "needs tls.client_ca to verify them against");

  const YAML::Node auth = mapping(root, "auth", {"token_file", "identities", "anonymous_role"});
  auto& a = cfg.auth;
  a.token_file = path(auth, "auth", "token_file", base_dir);
  const YAML::Node ids = auth ? auth["identities"] : YAML::Node();
  if (ids && !ids.IsNull()) {
    if (!ids.IsMap()) throw ConfigError("auth.identities", "must be a mapping NAME: ROLE");
    for (const auto& kv : ids) {
      if (!kv.first.IsScalar() || !kv.second.IsScalar() || kv.first.Scalar().empty())
        throw ConfigError("auth.identities", "entries must be NAME: ROLE");
      const std::string key = "auth.identities." + kv.first.Scalar();
      check_role(key, kv.second.Scalar(), false);
      a.identities[kv.first.Scalar()] = kv.second.Scalar();
    }
  }
  if (!a.identities.empty() && t.client_ca.empty())
    throw ConfigError("auth.identities",
                      "names client certificates: needs tls.client_ca to verify them");
  a.anonymous_role = value<std::string>(auth, "auth.anonymous_role", "anonymous_role", "");
  if (!a.anonymous_role.empty()) check_role("auth.anonymous_role", a.anonymous_role, true);

  const YAML::Node leases = mapping(root, "leases", {"enabled", "timeout_s"});
  cfg.leases.enabled = value<bool>(leases, "leases.enabled", "enabled", false);
  cfg.leases.timeout_s = value<double>(leases, "leases.timeout_s", "timeout_s", 10.0);
  if (!(cfg.leases.timeout_s >= 0.1 && cfg.leases.timeout_s <= 3600.0))
    throw ConfigError("leases.timeout_s", "must be a number in [0.1, 3600]");

  cfg.insecure = value<bool>(root, "insecure", "insecure", false);
  if (!t.enabled() && !cfg.insecure && !is_loopback_listen(cfg.listen))
    throw ConfigError("listen", "plaintext gRPC on '" + cfg.listen +
                                    "' is refused: only loopback addresses (127.0.0.1, ::1, "
                                    "localhost) may be served without TLS. Configure tls.cert and "
                                    "tls.key (docs/security.md), or set insecure: true to accept "
                                    "an unprotected network port");
}

}  // namespace spg::server
