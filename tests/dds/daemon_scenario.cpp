#include "daemon_scenario.hpp"

#include "spg/test/files.hpp"

namespace spg::ddstest {

std::string DaemonScenario::daemon_yaml(const std::string& gripper_id, const std::string& listen,
                                        const std::string& telemetry_extra) const {
  return "listen: " + listen + "\ngripper_id: " + gripper_id +
         "\nstorage:\n  path: \":memory:\"\n"
         "driver:\n  kind: mock\n  object: medium\n  time_scale: 20\n"
         "telemetry:\n  enabled: true\n  domain_id: 0\n  config: " +
         config_.string() + "\n  state_rate_hz: 50\n" + telemetry_extra;
}

Process DaemonScenario::start_daemon(const std::string& name, const std::string& yaml,
                                     std::string* address) {
  test::write_file(path(name + ".yaml"), yaml);
  Process p = spawn(
      {spgd(), "--config", path(name + ".yaml"), "--address-file", path(name + ".address")}, name);
  *address = test::wait_for_address(path(name + ".address"), p, seconds(60));
  return p;
}

std::string DaemonScenario::log_of(const std::string& name) const {
  return test::read_file_if_present(path(name + ".out")) +
         test::read_file_if_present(path(name + ".err"));
}

bool DaemonScenario::spgctl_ok(const std::string& address, const std::vector<std::string>& args,
                               const std::string& name, std::string* out) {
  std::vector<std::string> argv{spgctl(), "--address", address, "--timeout", "20"};
  argv.insert(argv.end(), args.begin(), args.end());
  const ExitStatus st = spawn(argv, name, false).wait(seconds(60));
  *out = log_of(name);
  return st.ok();
}

std::string DaemonScenario::make_keystore() {
  const std::string keys = path("keys").string();
  const ExitStatus st = spawn({"/bin/sh", SPG_DDS_MAKE_SECURITY, keys}, "make-dds-security", false)
                            .wait(seconds(120));
  return st.ok() ? keys : "";
}

}  // namespace spg::ddstest
