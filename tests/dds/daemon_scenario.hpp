#pragma once
// DdsScenario with real spgd processes (issue 12's tests): a per-test daemon config, start and
// log helpers, spgctl calls and the DDS Security test keystore (deploy/make-dds-security.sh).
#include <string>
#include <vector>

#include "scenario.hpp"

namespace spg::ddstest {

class DaemonScenario : public DdsScenario {
 protected:
  /// A daemon config: mock driver, in-memory storage, telemetry on this test's DDS config;
  /// `telemetry_extra` is appended inside the telemetry: section (indented two spaces).
  std::string daemon_yaml(const std::string& gripper_id, const std::string& listen = "127.0.0.1:0",
                          const std::string& telemetry_extra = "") const;
  /// Writes <name>.yaml and starts spgd on it; *address is "" if it never served.
  Process start_daemon(const std::string& name, const std::string& yaml, std::string* address);
  std::string log_of(const std::string& name) const;
  /// `spgctl --address A args...` to its end (bounded); its stdout+stderr in *out.
  bool spgctl_ok(const std::string& address, const std::vector<std::string>& args,
                 const std::string& name, std::string* out);
  /// Runs deploy/make-dds-security.sh into <scratch>/keys; returns that folder ("" on failure).
  std::string make_keystore();
};

}  // namespace spg::ddstest
