// Secure telemetry (issue 12, docs/security-dds.md): a real spgd with DDS Security on the test
// keystore of deploy/make-dds-security.sh. In one bounded window an authorised spg-telemetry
// receives state; a participant without security, one with an identity from another CA, one whose
// permissions are signed by another CA, and one not granted the state topic receive nothing.
#include <map>

#include "daemon_scenario.hpp"
#include "spg/test/files.hpp"

namespace spg::ddstest {
namespace {

const char* kGripper = "spg-secure";

/// The security options of spg-telemetry for one identity of the keystore `k`.
std::vector<std::string> identity(const std::string& k, const std::string& name,
                                  const std::string& identity_ca = "identity_ca",
                                  const std::string& permissions_ca = "permissions_ca",
                                  const std::string& governance = "governance") {
  return {"--identity-ca",
          k + "/" + identity_ca + ".pem",
          "--cert",
          k + "/" + name + ".pem",
          "--key",
          k + "/" + name + ".key",
          "--permissions-ca",
          k + "/" + permissions_ca + ".pem",
          "--governance",
          k + "/" + governance + ".p7s",
          "--permissions",
          k + "/permissions-" + name + ".p7s"};
}

std::string secure_telemetry(const std::string& k) {
  return "  security:\n    identity_ca: " + k + "/identity_ca.pem\n" +
         "    identity_certificate: " + k + "/spgd.pem\n    private_key: " + k + "/spgd.key\n" +
         "    permissions_ca: " + k + "/permissions_ca.pem\n    governance: " + k +
         "/governance.p7s\n    permissions: " + k + "/permissions-spgd.p7s\n";
}

class SecureDds : public DaemonScenario {};

TEST_F(SecureDds, OnlyTheAuthorisedSubscriberReceivesState) {
  const std::string k = make_keystore();
  ASSERT_NE(k, "") << log_of("make-dds-security");
  std::string address;
  Process spgd =
      start_daemon("spgd", daemon_yaml(kGripper, "127.0.0.1:0", secure_telemetry(k)), &address);
  ASSERT_NE(address, "") << log_of("spgd");
  ASSERT_NE(log_of("spgd").find("DDS Security on"), std::string::npos) << log_of("spgd");

  // Every subscriber runs the same bounded window; the authorised one must see state in it.
  const std::vector<std::string> base{client(), "--config", config_.string(), "--topic",
                                      "state",  "--json",   "--duration",     "30"};
  const std::map<std::string, std::vector<std::string>> who{
      {"reader", identity(k, "reader")},
      {"plain", {}},
      {"rogue", identity(k, "rogue", "rogue_ca", "permissions_ca", "governance")},
      {"forged", identity(k, "forged", "identity_ca", "rogue_ca", "governance-rogue")},
      {"nostate", identity(k, "nostate")}};
  std::map<std::string, Process> subs;
  for (const auto& [name, sec] : who) {
    std::vector<std::string> argv = base;
    argv.insert(argv.end(), sec.begin(), sec.end());
    subs.emplace(name, spawn(argv, name));
  }
  std::map<std::string, ExitStatus> ends;
  for (auto& [name, p] : subs) ends[name] = p.wait(seconds(90));
  const ExitStatus de = spgd.stop(seconds(60));
  EXPECT_TRUE(de.ok()) << "spgd on SIGTERM: " << de.describe();

  const auto states = [&](const std::string& name) {
    return lines_of(path(name + ".out"), "state");
  };
  EXPECT_TRUE(ends["reader"].ok()) << ends["reader"].describe() << "\n" << log_of("reader");
  ASSERT_FALSE(states("reader").empty()) << "the authorised subscriber got no state\n"
                                         << log_of("reader") << log_of("spgd");
  EXPECT_EQ(json_str(states("reader").front(), "gripper_id"), kGripper);
  std::printf("  authorised: %zu state samples in the window\n", states("reader").size());
  for (const std::string name : {"plain", "rogue", "forged"}) {
    EXPECT_TRUE(ends[name].ok()) << name << " runs its window: " << ends[name].describe() << "\n"
                                 << log_of(name);
    EXPECT_EQ(states(name).size(), 0u) << name << " received state it must not see";
  }
  // Not granted the state topic: its own access control refuses the topic at once.
  EXPECT_EQ(ends["nostate"].exit_code(), 2) << log_of("nostate");
  EXPECT_EQ(states("nostate").size(), 0u);
  EXPECT_NE(log_of("nostate").find("Not Allowed By Security"), std::string::npos)
      << log_of("nostate");
}

TEST_F(SecureDds, AnUnreadableKeystoreFileIsAConfigError) {
  const std::string k = path("no-keys").string();
  std::string address;
  Process spgd =
      start_daemon("spgd", daemon_yaml(kGripper, "127.0.0.1:0", secure_telemetry(k)), &address);
  EXPECT_EQ(address, "");
  const ExitStatus st = spgd.wait(seconds(30));
  EXPECT_EQ(st.exit_code(), 2) << log_of("spgd");
  EXPECT_NE(log_of("spgd").find("telemetry.security.identity_ca"), std::string::npos)
      << log_of("spgd");
}

}  // namespace
}  // namespace spg::ddstest
