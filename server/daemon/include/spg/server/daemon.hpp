#pragma once
// spgd assembled: storage, driver, controller, gRPC server (with health and reflection) and the
// DDS telemetry. Used by main() and by the in-process tests.
#include <chrono>
#include <functional>
#include <memory>
#include <string>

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

/// Writes text to path atomically (temporary file + rename). Throws spg::Unavailable.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace spg::server
