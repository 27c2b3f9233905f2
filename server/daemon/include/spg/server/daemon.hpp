#pragma once
// spgd assembled: storage, driver, controller, gRPC server (with health and reflection) and the
// DDS telemetry. Used by main() and by the in-process tests.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "spg/domain/records.hpp"
#include "spg/server/config.hpp"

namespace spg::server {

/// What tests inject into an in-process daemon.
struct DaemonHooks {
  /// Monotonic clock of the control lease (empty: std::chrono::steady_clock).
  std::function<std::chrono::steady_clock::time_point()> lease_clock;
};

class Daemon {
 public:
  /// Opens the storage (seeding it on first start), builds, configures and activates the driver,
  /// starts telemetry (failures are logged, not fatal) and the gRPC server. Throws ConfigError
  /// for driver parameters the driver refuses (before the storage is opened) and spg::Error
  /// (Unavailable) for storage, driver or listen failures.
  /// TLS files and the token file are read before the storage is opened (ConfigError).
  explicit Daemon(DaemonConfig config, DaemonHooks hooks = {});
  ~Daemon();  ///< shuts down if still running
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// The bound address, e.g. "127.0.0.1:43211".
  const std::string& address() const noexcept;
  int port() const noexcept;

  /// Stops accepting calls, cancels running ones after `grace`, vents, deactivates the driver.
  /// Idempotent.
  void shutdown(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The templates a first start seeds (docs/daemon.md, "First start"): `storage.templates` if set;
/// else, with driver.kind mock, the mock's four tubes measured by their own simulated compression
/// test (source "mock_compression_test": the mock's objects are the study's Table 18, so Table 18
/// as templates would check the mock against its own definition); else (real hardware, replay)
/// the study's Table 18 (source "builtin"). Throws spg::Error on a bad table or mock parameter.
std::vector<domain::StoredTemplate> seed_templates(const DaemonConfig& config);

/// Writes text to path atomically (temporary file + rename). Throws spg::Unavailable.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace spg::server
